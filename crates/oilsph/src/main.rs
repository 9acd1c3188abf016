//! The `oilsph` binary: parses the command line and hands over to [`oilsph::run`].

fn main() {
    let code = oilsph::run(std::env::args_os());
    std::process::exit(code);
}
