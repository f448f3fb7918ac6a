//! The `jaclab` binary: see `jaclab --help`.

fn main() -> std::process::ExitCode {
    jaclab::cli::main()
}
