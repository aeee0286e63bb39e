use clap::Parser;
use clap::error::ErrorKind;
use std::process::ExitCode;
use wheelflat::cli::{Cli, Command, error_text, run};

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // One line: clap's first paragraph names the argument and what was wrong with it.
            let text = e.render().to_string();
            let first: Vec<&str> = text
                .lines()
                .take_while(|l| !l.trim().is_empty())
                .map(str::trim)
                .collect();
            eprintln!("{} (see wheelflat --help)", first.join(" "));
            return ExitCode::from(2);
        }
    };
    let command = cli.command.unwrap_or(Command::Explore { preset: None });
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    match run(&command, &mut out).and_then(|()| std::io::Write::flush(&mut out).map_err(Into::into)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_text(&e));
            ExitCode::FAILURE
        }
    }
}
