//! The `hemopt` binary: parse the command line, run it, report one line on
//! failure with the exit status of [`hemopt::error`]: 0 done, 1 a failed
//! computation or write, 2 bad input, 141 standard output closed, 128 + the
//! signal for a run ended by one ([`hemopt::output::cleanup`]). Before anything
//! else, rayon's pool is capped ([`hemopt::cli::args::thread_cap`]).

use std::sync::atomic::{AtomicBool, Ordering};

use clap::error::ErrorKind;
use clap::Parser;
use hemopt::error::{HemoptError, EXIT_BROKEN_PIPE};
use hemopt::output::stdout::note;

/// Commands that only group subcommands.
const GROUPS: [&str; 1] = ["study"];

fn main() {
    install_panic_hook();
    cap_threads();
    hemopt::output::cleanup::watch_signals();
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    if let Some(e) = hemopt::cli::repeated_global(&args) {
        note(&e.to_string());
        std::process::exit(e.exit_code());
    }
    let cli = match hemopt::cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => std::process::exit(parse_error(&e)),
    };
    match hemopt::cli::run(cli) {
        Ok(()) => {}
        Err(HemoptError::BrokenPipe) => std::process::exit(EXIT_BROKEN_PIPE),
        Err(e) => {
            note(&e.to_string());
            std::process::exit(e.exit_code());
        }
    }
}

/// Build rayon's pool with at most [`hemopt::cli::args::THREADS_PER_CORE`]
/// threads per core, saying so when `RAYON_NUM_THREADS` asked for more.
fn cap_threads() {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let asked = std::env::var("RAYON_NUM_THREADS").ok();
    if let Some((n, why)) = hemopt::cli::args::thread_cap(asked.as_deref(), cores) {
        if rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .is_ok()
        {
            note(&why);
        }
    }
}

/// Report a command line clap refused (or help asked for); returns the status.
fn parse_error(e: &clap::Error) -> i32 {
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => match e.print() {
            Ok(()) => 0,
            Err(err) if err.kind() == std::io::ErrorKind::BrokenPipe => EXIT_BROKEN_PIPE,
            Err(err) => {
                note(&format!("cannot write standard output: {err}"));
                1
            }
        },
        ErrorKind::MissingSubcommand | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let args: Vec<String> = std::env::args_os()
                .skip(1)
                .map(|a| a.to_string_lossy().into_owned())
                .collect();
            let path: Vec<&str> = args
                .iter()
                .map(String::as_str)
                .filter(|a| GROUPS.contains(a))
                .take(1)
                .collect();
            note(&hemopt::cli::usage_line(&path));
            2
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
            note(line.trim_end());
            2
        }
    }
}

/// A panic is a bug: say so on one line (once, whichever thread panics), and
/// let the process end with Rust's status 101.
fn install_panic_hook() {
    static SAID: AtomicBool = AtomicBool::new(false);
    std::panic::set_hook(Box::new(|info| {
        if SAID.swap(true, Ordering::SeqCst) {
            return;
        }
        let what = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".to_string());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        note(&format!(
            "internal error: {}{at}; please report it",
            what.replace('\n', " ")
        ));
    }));
}
