//! Any text run in the sandbox under a small budget: never a panic, never a hang, never an abort.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        robo_fuzz::run(text);
    }
});
