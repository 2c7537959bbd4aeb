//! The `bike` binary: the command line of [`bike_cli::main`].

fn main() -> std::process::ExitCode {
    bike_cli::main()
}
