//! Any text through the parser, the checker and the formatter: never a panic, and formatting keeps the
//! syntax tree and is idempotent.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        robo_fuzz::check(text);
        robo_fuzz::check_fmt(text);
    }
});
