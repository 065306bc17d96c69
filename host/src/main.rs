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
                    // One line: clap's first line names the argument and what is allowed;
                    // when it ends in a colon, the indented lines after it are the list
                    // it announces (e.g. the missing arguments).
                    let text = e.to_string();
                    let mut lines = text.lines();
                    let mut line = lines
                        .next()
                        .unwrap_or("invalid arguments")
                        .trim_start_matches("error: ")
                        .to_string();
                    if line.ends_with(':') {
                        let items: Vec<&str> = lines
                            .take_while(|l| l.starts_with(' ') && !l.trim().is_empty())
                            .map(str::trim)
                            .collect();
                        line = format!("{line} {}", items.join(", "));
                    }
                    eprintln!("hemopt: {}", line.trim_end());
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
