use std::process::ExitCode;

fn main() -> ExitCode {
    match gaswalk::cli::main(std::env::args_os().collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            gaswalk::say!("gaswalk: error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
