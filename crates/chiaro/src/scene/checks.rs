//! The vocabulary of scene checks: a problem (key and reason), the ranges a
//! number may lie in, and the checks of one number, vector or count with
//! their one-line reasons. `validate` states a scene's rules with them;
//! `arrays` and the readers share them.

use super::limits::*;
use crate::error::show_number;
use glam::Vec3;
use std::fmt::Display;

/// What is wrong with a scene: the dotted path of the key (`objects.3.radius`) and why.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Problem {
    pub key: String,
    pub why: String,
}

impl Problem {
    pub fn new(key: &str, why: impl Into<String>) -> Problem {
        Problem { key: key.to_string(), why: why.into() }
    }
}

/// The outcome of a check.
pub(crate) type Checked = std::result::Result<(), Problem>;

/// The range a number must lie in.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Bounds {
    Any,
    /// x > 0.
    Positive,
    /// x >= 0.
    NonNegative,
    /// x != 0.
    NonZero,
    /// min <= x <= max.
    Closed(f32, f32),
    /// min < x < max.
    Open(f32, f32),
}

impl Bounds {
    /// Ka, Kd, Ks, opacities.
    pub const UNIT: Bounds = Bounds::Closed(0.0, 1.0);
    /// Colours and intensities.
    pub const COLOR: Bounds = Bounds::NonNegative;
    /// Scale factors (negative mirrors).
    pub const SCALE: Bounds = Bounds::NonZero;

    fn admits(self, x: f32) -> bool {
        match self {
            Bounds::Any => true,
            Bounds::Positive => x > 0.0,
            Bounds::NonNegative => x >= 0.0,
            Bounds::NonZero => x != 0.0,
            Bounds::Closed(min, max) => (min..=max).contains(&x),
            Bounds::Open(min, max) => x > min && x < max,
        }
    }

    fn describe(self) -> String {
        match self {
            Bounds::Any => "finite".to_string(),
            Bounds::Positive => "> 0".to_string(),
            Bounds::NonNegative => ">= 0".to_string(),
            Bounds::NonZero => "non-zero".to_string(),
            Bounds::Closed(min, max) => format!("in {min}..={max}"),
            Bounds::Open(min, max) => format!("strictly between {min} and {max}"),
        }
    }
}

/// The whole numbers a key admits.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Whole {
    /// min..=max.
    Range(u32, u32),
    OneOf(&'static [u32]),
}

pub(crate) const IMAGE_SIDE: Whole = Whole::Range(1, MAX_IMAGE_SIDE_PX);
pub(crate) const SAMPLES: Whole = Whole::OneOf(&SAMPLE_COUNTS);
pub(crate) const SEGMENTS: Whole = Whole::Range(MIN_SEGMENTS, MAX_SEGMENTS);
pub(crate) const PATCH_SEGMENTS: Whole = Whole::Range(MIN_PATCH_SEGMENTS, MAX_PATCH_SEGMENTS);
pub(crate) const SHADOW_MAP: Whole = Whole::Range(MIN_SHADOW_MAP_PX, MAX_SHADOW_MAP_PX);
pub(crate) const SHADOW_SAMPLES: Whole = Whole::Range(1, MAX_SHADOW_SAMPLES);
pub(crate) const ANISOTROPY: Whole = Whole::Range(1, MAX_ANISOTROPY);

impl Whole {
    /// `n` (as written, so a negative one is shown as it is) against the rule.
    pub fn check(self, key: &str, n: i64) -> Checked {
        let admits = |n: u32| match self {
            Whole::Range(min, max) => (min..=max).contains(&n),
            Whole::OneOf(list) => list.contains(&n),
        };
        if u32::try_from(n).is_ok_and(admits) {
            return Ok(());
        }
        let rule = match self {
            Whole::Range(min, max) => format!("in {min}..={max}"),
            Whole::OneOf(list) => format!("one of {list:?}"),
        };
        Err(Problem::new(key, format!("`{key}` must be {rule}, got {n}")))
    }
}

/// "`camera.fov` is NaN: numbers must be finite".
pub(crate) fn not_finite(key: &str, x: impl Display) -> Problem {
    Problem::new(key, format!("`{key}` is {x}: numbers must be finite"))
}

/// A finite number within `bounds`.
pub(crate) fn number(key: &str, x: f32, bounds: Bounds) -> Checked {
    if !x.is_finite() {
        return Err(not_finite(key, x));
    }
    if !bounds.admits(x) {
        return Err(Problem::new(key, format!("`{key}` must be {}, got {}", bounds.describe(), show_number(x))));
    }
    Ok(())
}

/// Each component (`key.0`, `key.1` ...) a finite number within `bounds`.
pub(crate) fn components(key: &str, xs: &[f32], bounds: Bounds) -> Checked {
    for (i, &x) in xs.iter().enumerate() {
        number(&format!("{key}.{i}"), x, bounds)?;
    }
    Ok(())
}

pub(crate) fn vec3(key: &str, v: Vec3, bounds: Bounds) -> Checked {
    components(key, &v.to_array(), bounds)
}

pub(crate) fn optional(key: &str, x: Option<f32>, bounds: Bounds) -> Checked {
    x.map_or(Ok(()), |x| number(key, x, bounds))
}

/// "[1, 0, 0]".
pub(crate) fn show(v: Vec3) -> String {
    format!("[{}, {}, {}]", show_number(v.x), show_number(v.y), show_number(v.z))
}

/// A direction that must not be zero.
pub(crate) fn direction(key: &str, v: Vec3) -> Checked {
    vec3(key, v, Bounds::Any)?;
    if v.try_normalize().is_none() {
        return Err(Problem::new(key, format!("`{key}` must be a non-zero direction, got {}", show(v))));
    }
    Ok(())
}

/// "`sections.0.objects.1` = 5: there is no object 5 (the scene has 4 objects, 0..=3)".
pub(crate) fn no_object(key: &str, index: i64, object_count: usize) -> Problem {
    let have = match object_count {
        0 => "the scene has no objects".to_string(),
        n => format!("the scene has {n} objects, 0..={}", n - 1),
    };
    Problem::new(key, format!("`{key}` = {index}: there is no object {index} ({have})"))
}
