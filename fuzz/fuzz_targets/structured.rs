//! Mostly valid programs, generated from the builtins' own signatures, run in the sandbox: never a panic,
//! a hang or an abort, and never a printed NaN or infinity (the generator writes no strings that could
//! contain those words).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let program = robo_fuzz::generate(data);
    robo_fuzz::check_fmt(&program);
    let printed = robo_fuzz::run(&program);
    robo_fuzz::assert_finite(&program, &printed);
});
