#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| mdl_fuzzing::run("analysis", data));
