//! The `jaclab` binary: see `jaclab --help`.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    jaclab::cli::main()
}

/// The web build has no binary: the page starts the library's `app::web` entry instead.
#[cfg(target_arch = "wasm32")]
fn main() {}
