//! A Toml scene (`chiaro_fuzz::scene_input`).
#![no_main]

use chiaro::SceneFormat;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| chiaro_fuzz::scene_input(data, SceneFormat::Toml, "fuzz.toml"));
