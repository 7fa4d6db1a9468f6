//! The `marrt` command line: a thin layer over the library (see `src/cli/`).

fn main() {
    eprintln!("marrt: the command line is being built");
    std::process::exit(2);
}
