use clap::Parser;

fn main() {
    let cli = match hemopt::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    std::process::exit(0);
                }
                _ => {
                    // One line: clap's first line names the argument and what is allowed.
                    let text = e.to_string();
                    let line = text.lines().next().unwrap_or("invalid arguments");
                    eprintln!("hemopt: {}", line.trim_start_matches("error: "));
                    std::process::exit(2);
                }
            }
        }
    };
    if let Err(e) = hemopt::cli::run(cli) {
        eprintln!("hemopt: {e}");
        std::process::exit(e.exit_code());
    }
}
