//! The `robo` binary: parses the command line and runs it on a thread with a large stack.

use clap::Parser;

fn main() {
    let cli = robo::cli::Cli::parse();
    // Deeply nested scripts recurse in the parser and evaluator: give them room.
    let code = std::thread::Builder::new()
        .stack_size(512 * 1024 * 1024)
        .spawn(move || robo::cli::main_with(cli))
        .ok()
        .and_then(|h| h.join().ok())
        .unwrap_or(2);
    std::process::exit(code);
}
