//! The payload of a binary PLY (little or big endian), decoded straight
//! from the header's property layout: a value is one fixed-size number, a
//! list a count and that many numbers. Each property's slot is looked up
//! once per element, not by name per entry, and nothing is allocated per
//! entry (the `ply-rs-bw` reader builds a property map per entry and runs
//! at about a fifth of the speed). `ply.rs` reads the header with
//! `ply-rs-bw` and checks every entry the same way in both encodings.

use ply_rs_bw::ply::{ElementDef, PropertyType, ScalarType};
use std::io::{self, BufRead};

/// The entries of one element, read one at a time.
pub(super) struct Entries<'a, R: BufRead> {
    reader: &'a mut R,
    big_endian: bool,
    fields: Vec<Field>,
}

/// One property as decoded: a scalar read into a slot (or skipped), or a
/// list (count type, item type) read into the list (or skipped).
#[derive(Clone, Copy)]
enum Field {
    Scalar(Number, Option<usize>),
    List(Number, Number, bool),
}

/// The PLY number types.
#[derive(Clone, Copy)]
enum Number {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Number {
    fn of(t: &ScalarType) -> Number {
        match t {
            ScalarType::Char => Number::I8,
            ScalarType::UChar => Number::U8,
            ScalarType::Short => Number::I16,
            ScalarType::UShort => Number::U16,
            ScalarType::Int => Number::I32,
            ScalarType::UInt => Number::U32,
            ScalarType::Float => Number::F32,
            ScalarType::Double => Number::F64,
        }
    }

    fn bytes(self) -> usize {
        match self {
            Number::I8 | Number::U8 => 1,
            Number::I16 | Number::U16 => 2,
            Number::I32 | Number::U32 | Number::F32 => 4,
            Number::F64 => 8,
        }
    }
}

impl<'a, R: BufRead> Entries<'a, R> {
    /// `slot(name)`: where a property's value goes (a scalar's index in the
    /// values; any slot for the one list wanted), None to skip it.
    pub fn new(reader: &'a mut R, big_endian: bool, def: &ElementDef, slot: impl Fn(&str) -> Option<usize>) -> Self {
        let fields = def
            .properties
            .iter()
            .map(|(name, p)| match &p.data_type {
                PropertyType::Scalar(t) => Field::Scalar(Number::of(t), slot(name)),
                PropertyType::List(count, item) => Field::List(Number::of(count), Number::of(item), slot(name).is_some()),
            })
            .collect();
        Entries { reader, big_endian, fields }
    }

    /// Reads the next entry: each slotted scalar into `values[slot]` (a
    /// slot past the values is skipped), the wanted list's items into `list`
    /// (cleared first). Decoded in place from the reader's buffer when the
    /// whole entry is there (`decode`, which takes a list's items at once),
    /// else number by number (which reports where the data ends). One loop
    /// for both, over a number source, costs 28% more instructions.
    pub fn read(&mut self, values: &mut [f64], list: &mut Vec<f64>) -> io::Result<()> {
        let buffered = self.reader.fill_buf()?;
        if let Some(used) = decode(&self.fields, self.big_endian, buffered, values, list) {
            self.reader.consume(used);
            return Ok(());
        }
        for k in 0..self.fields.len() {
            match self.fields[k] {
                Field::Scalar(t, slot) => {
                    let v = self.number(t)?;
                    if let Some(value) = slot.and_then(|s| values.get_mut(s)) {
                        *value = v;
                    }
                }
                Field::List(count_type, t, wanted) => {
                    let count = list_length(self.number(count_type)?)?;
                    if wanted {
                        list.clear();
                    }
                    for _ in 0..count {
                        let v = self.number(t)?;
                        if wanted {
                            list.push(v);
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// One number of type `t`, read on its own.
    fn number(&mut self, t: Number) -> io::Result<f64> {
        let mut b = [0u8; 8];
        let bytes = &mut b[..t.bytes()];
        self.reader.read_exact(bytes)?;
        Ok(t.decode(bytes, self.big_endian))
    }
}

/// An entry decoded from `bytes` as `Entries::read` does: the bytes it
/// took, or None when it does not end within them (or a list length is
/// negative, which the slow path reports).
fn decode(fields: &[Field], big_endian: bool, bytes: &[u8], values: &mut [f64], list: &mut Vec<f64>) -> Option<usize> {
    let mut at = 0;
    for &field in fields {
        match field {
            Field::Scalar(t, slot) => {
                let v = take(bytes, &mut at, t, big_endian)?;
                if let Some(value) = slot.and_then(|s| values.get_mut(s)) {
                    *value = v;
                }
            }
            Field::List(count_type, t, wanted) => {
                let count = list_length(take(bytes, &mut at, count_type, big_endian)?).ok()? as usize;
                let items = bytes.get(at..at.checked_add(count.checked_mul(t.bytes())?)?)?;
                if wanted {
                    list.clear();
                    list.extend(items.chunks_exact(t.bytes()).map(|item| t.decode(item, big_endian)));
                }
                at += items.len();
            }
        }
    }
    Some(at)
}

/// The number of type `t` at `bytes[*at..]`, moving `at` past it; None past the end.
#[inline(always)]
fn take(bytes: &[u8], at: &mut usize, t: Number, big_endian: bool) -> Option<f64> {
    let v = t.decode(bytes.get(*at..*at + t.bytes())?, big_endian);
    *at += t.bytes();
    Some(v)
}

/// A list's length as read, refused when negative.
fn list_length(count: f64) -> io::Result<u64> {
    if count < 0.0 {
        return Err(io::Error::new(io::ErrorKind::InvalidData, format!("a list has a negative length {count}")));
    }
    Ok(count as u64)
}

impl Number {
    /// The number in `bytes` (exactly its size), exactly as f64.
    #[inline(always)]
    fn decode(self, bytes: &[u8], big_endian: bool) -> f64 {
        macro_rules! number {
            ($t:ty) => {{
                let a = bytes.try_into().unwrap_or_default();
                if big_endian {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }
            }};
        }
        match self {
            Number::I8 => f64::from(number!(i8)),
            Number::U8 => f64::from(number!(u8)),
            Number::I16 => f64::from(number!(i16)),
            Number::U16 => f64::from(number!(u16)),
            Number::I32 => f64::from(number!(i32)),
            Number::U32 => f64::from(number!(u32)),
            Number::F32 => f64::from(number!(f32)),
            Number::F64 => number!(f64),
        }
    }
}

/// Bytes of one number of type `t`.
pub(super) fn size(t: &ScalarType) -> usize {
    Number::of(t).bytes()
}
