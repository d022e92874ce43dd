//! Lane types: eight f32 values processed together, so shading loops are
//! written once, read like scalar maths, and compile to SIMD (the compiler
//! vectorises these fixed-size loops; there are no intrinsics anywhere).
//! `Lane` is what a formula needs of its numbers, implemented by `f32` and
//! `F32x8`, so each formula is written once for one lane and for eight;
//! `V3` is a 3-vector of either (`Vec3x8`: eight, structure-of-arrays).

// Index loops over the lanes are the form the compiler vectorises.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

pub const LANES: usize = 8;

/// Eight f32 lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F32x8(pub [f32; LANES]);

/// Eight lane masks: all bits set for true.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C, align(32))]
pub struct Mask8(pub [u32; LANES]);

macro_rules! lanewise {
    ($a:expr, |$i:ident| $e:expr) => {{
        let mut out = [Default::default(); LANES];
        for $i in 0..LANES {
            out[$i] = $e;
        }
        let _ = &$a;
        out
    }};
}

impl F32x8 {
    pub const ZERO: F32x8 = F32x8([0.0; LANES]);
    pub const ONE: F32x8 = F32x8([1.0; LANES]);

    #[inline(always)]
    pub fn splat(v: f32) -> F32x8 {
        F32x8([v; LANES])
    }

    #[inline(always)]
    pub fn max(self, o: F32x8) -> F32x8 {
        F32x8(lanewise!(self, |i| if self.0[i] > o.0[i] { self.0[i] } else { o.0[i] }))
    }

    #[inline(always)]
    pub fn sqrt(self) -> F32x8 {
        F32x8(lanewise!(self, |i| self.0[i].sqrt()))
    }

    #[inline(always)]
    pub fn gt(self, o: F32x8) -> Mask8 {
        Mask8(lanewise!(self, |i| if self.0[i] > o.0[i] { u32::MAX } else { 0 }))
    }

    /// Lane-wise `mask ? self : other`.
    #[inline(always)]
    pub fn select(mask: Mask8, a: F32x8, b: F32x8) -> F32x8 {
        F32x8(lanewise!(a, |i| f32::from_bits((a.0[i].to_bits() & mask.0[i]) | (b.0[i].to_bits() & !mask.0[i]))))
    }

    /// log2(x) for x > 0 (relative error ~1e-7): x = m·2^e with m in
    /// [√½, √2), log2 m = (2/ln 2)·atanh(t), t = (m − 1)/(m + 1), by its series.
    #[inline(always)]
    pub fn log2(self) -> F32x8 {
        const SQRT_HALF_BITS: u32 = 0x3f35_04f3;
        let mut out = [0.0f32; LANES];
        for i in 0..LANES {
            let bits = self.0[i].to_bits();
            // e = floor(log2(x / √½)), taken from the exponent field.
            let e = (bits.wrapping_sub(SQRT_HALF_BITS) as i32) >> 23;
            let m = f32::from_bits(bits.wrapping_sub((e as u32) << 23));
            let t = (m - 1.0) / (m + 1.0);
            let t2 = t * t;
            let two_atanh = t * (2.0 + t2 * (2.0 / 3.0 + t2 * (2.0 / 5.0 + t2 * (2.0 / 7.0 + t2 * (2.0 / 9.0)))));
            out[i] = e as f32 + two_atanh * std::f32::consts::LOG2_E;
        }
        F32x8(out)
    }

    /// 2^y (relative error ~2e-7), for y ≥ −126: y = k + f with k an integer
    /// and |f| ≤ ½; 2^k from the exponent bits, 2^f = e^(f ln 2) by its series.
    #[inline(always)]
    pub fn exp2(self) -> F32x8 {
        const ROUND: f32 = 12_582_912.0; // 1.5·2^23: adding it rounds to an integer.
        const ROUND_BITS: i32 = 0x4b40_0000; // the bits of ROUND
        let mut out = [0.0f32; LANES];
        for i in 0..LANES {
            // max and min (unlike clamp) take NaN to a bound.
            #[allow(clippy::manual_clamp)]
            let y = self.0[i].max(-126.0).min(127.0);
            let rounded = y + ROUND;
            let k = rounded - ROUND;
            // The low mantissa bits of `rounded` hold k: no float-to-int conversion.
            let k_int = (rounded.to_bits() as i32).wrapping_sub(ROUND_BITS);
            let f = (y - k) * std::f32::consts::LN_2;
            let p = 1.0 + f * (1.0 + f * (0.5 + f * (1.0 / 6.0 + f * (1.0 / 24.0 + f * (1.0 / 120.0 + f * (1.0 / 720.0))))));
            out[i] = p * f32::from_bits(((k_int + 127) as u32) << 23);
        }
        F32x8(out)
    }

    /// x^n for x ≥ 0 (0 where x ≤ 0): 2^(n·log2 x).
    #[inline(always)]
    pub fn powf(self, n: f32) -> F32x8 {
        let positive = self.gt(F32x8::ZERO);
        let safe = F32x8::select(positive, self, F32x8::ONE);
        F32x8::select(positive, (safe.log2() * F32x8::splat(n)).exp2(), F32x8::ZERO)
    }
}

macro_rules! binary_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F32x8 {
            type Output = F32x8;
            #[inline(always)]
            fn $method(self, o: F32x8) -> F32x8 {
                F32x8(lanewise!(self, |i| self.0[i] $op o.0[i]))
            }
        }
    };
}
binary_op!(Add, add, +);
binary_op!(Sub, sub, -);
binary_op!(Mul, mul, *);
binary_op!(Div, div, /);

impl Neg for F32x8 {
    type Output = F32x8;
    #[inline(always)]
    fn neg(self) -> F32x8 {
        F32x8(lanewise!(self, |i| -self.0[i]))
    }
}

impl AddAssign for F32x8 {
    #[inline(always)]
    fn add_assign(&mut self, o: F32x8) {
        *self = *self + o;
    }
}

/// What the shading formulas need of a number, so that each is written once
/// and runs on one value (`f32`) or on eight lanes (`F32x8`).
pub trait Lane:
    Copy + Default + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    fn splat(v: f32) -> Self;
    fn max(self, o: Self) -> Self;
    fn sqrt(self) -> Self;
    /// Lane-wise: `a` where `self > 0`, else `b`.
    fn where_positive(self, a: Self, b: Self) -> Self;
    /// x^n where x > 0, and 0 where x ≤ 0.
    fn pow_positive(self, n: f32) -> Self;
}

impl Lane for f32 {
    #[inline(always)]
    fn splat(v: f32) -> f32 {
        v
    }
    #[inline(always)]
    fn max(self, o: f32) -> f32 {
        if self > o {
            self
        } else {
            o
        }
    }
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn where_positive(self, a: f32, b: f32) -> f32 {
        if self > 0.0 {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn pow_positive(self, n: f32) -> f32 {
        if self > 0.0 {
            self.powf(n)
        } else {
            0.0
        }
    }
}

impl Lane for F32x8 {
    #[inline(always)]
    fn splat(v: f32) -> F32x8 {
        F32x8::splat(v)
    }
    #[inline(always)]
    fn max(self, o: F32x8) -> F32x8 {
        F32x8::max(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> F32x8 {
        F32x8::sqrt(self)
    }
    #[inline(always)]
    fn where_positive(self, a: F32x8, b: F32x8) -> F32x8 {
        F32x8::select(self.gt(F32x8::ZERO), a, b)
    }
    #[inline(always)]
    fn pow_positive(self, n: f32) -> F32x8 {
        self.powf(n)
    }
}

/// A 3-vector of lanes: one vector (`V3<f32>`) or eight in
/// structure-of-arrays form (`Vec3x8`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3<L> {
    pub x: L,
    pub y: L,
    pub z: L,
}

/// Eight 3-vectors, one per lane.
pub type Vec3x8 = V3<F32x8>;

impl<L: Lane> V3<L> {
    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: glam::Vec3) -> V3<L> {
        V3 { x: L::splat(v.x), y: L::splat(v.y), z: L::splat(v.z) }
    }

    #[inline(always)]
    pub fn dot(self, o: V3<L>) -> L {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline(always)]
    pub fn scale(self, s: L) -> V3<L> {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// v / |v|, and 0 where |v| = 0.
    #[inline(always)]
    pub fn normalize_or_zero(self) -> V3<L> {
        let len2 = self.dot(self);
        let inv = len2.where_positive(L::splat(1.0) / len2.sqrt(), L::splat(0.0));
        self.scale(inv)
    }

    /// b0·a0 + b1·a1 + b2·a2: the value at barycentrics `b` of one given at
    /// a triangle's three corners.
    #[inline(always)]
    pub fn blend(a: &[glam::Vec3; 3], b: [L; 3]) -> V3<L> {
        V3::splat(a[0]).scale(b[0]) + V3::splat(a[1]).scale(b[1]) + V3::splat(a[2]).scale(b[2])
    }
}

impl From<glam::Vec3> for V3<f32> {
    #[inline(always)]
    fn from(v: glam::Vec3) -> V3<f32> {
        V3 { x: v.x, y: v.y, z: v.z }
    }
}

impl From<V3<f32>> for glam::Vec3 {
    #[inline(always)]
    fn from(v: V3<f32>) -> glam::Vec3 {
        glam::Vec3::new(v.x, v.y, v.z)
    }
}

impl Vec3x8 {
    /// Lane `i` as a glam vector.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> glam::Vec3 {
        glam::Vec3::new(self.x.0[i], self.y.0[i], self.z.0[i])
    }

    #[inline(always)]
    pub fn set_lane(&mut self, i: usize, v: glam::Vec3) {
        self.x.0[i] = v.x;
        self.y.0[i] = v.y;
        self.z.0[i] = v.z;
    }
}

impl<L: Lane> Add for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn add(self, o: V3<L>) -> V3<L> {
        V3 { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

/// Lane-wise product, component by component.
impl<L: Lane> Mul for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn mul(self, o: V3<L>) -> V3<L> {
        V3 { x: self.x * o.x, y: self.y * o.y, z: self.z * o.z }
    }
}

impl<L: Lane> Sub for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn sub(self, o: V3<L>) -> V3<L> {
        V3 { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl<L: Lane> Neg for V3<L> {
    type Output = V3<L>;
    #[inline(always)]
    fn neg(self) -> V3<L> {
        V3 { x: -self.x, y: -self.y, z: -self.z }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log2_exp2_powf_match_the_library_functions() {
        let (mut worst_log, mut worst_exp, mut worst_pow) = (0.0f32, 0.0f32, 0.0f32);
        for k in 0..20_000 {
            let x = 1e-6f32 + k as f32 * 5e-5;
            let lanes = F32x8::splat(x);
            let log_err = (lanes.log2().0[0] - x.log2()).abs();
            let exp_err = ((F32x8::splat(-x * 30.0).exp2().0[0] - (-x * 30.0).exp2()) / (-x * 30.0).exp2()).abs();
            let pow_err = (F32x8::splat(x.min(1.0)).powf(40.0).0[0] - x.min(1.0).powf(40.0)).abs();
            worst_log = worst_log.max(log_err);
            worst_exp = worst_exp.max(exp_err);
            worst_pow = worst_pow.max(pow_err);
        }
        assert!(worst_log < 1e-6, "log2: absolute error {worst_log}");
        assert!(worst_exp < 1e-6, "exp2: relative error {worst_exp}");
        assert!(worst_pow < 1e-5, "powf: absolute error {worst_pow}");
        assert_eq!(F32x8::splat(0.0).powf(5.0).0[0], 0.0);
        assert_eq!(F32x8::splat(-1.0).powf(5.0).0[0], 0.0);
    }
}
