//! The `mdbook-inloop` command mdBook runs: `mdbook-inloop supports RENDERER` (every
//! renderer: the HTML one gets the widgets, the others their text), then
//! `[context, book]` on stdin and the book on stdout. An error is printed on stderr with
//! the file and line at fault and the build stops.

use std::io::{Read, Write};
use std::process::ExitCode;

const USAGE: &str = "usage: mdbook-inloop [supports RENDERER | --version]\n\
    An mdBook preprocessor: add [preprocessor.inloop] to book.toml and mdBook runs it.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["supports", _renderer] => return ExitCode::SUCCESS,
        ["--version" | "-V"] => {
            println!(
                "mdbook-inloop {} (tested with mdBook {})",
                env!("CARGO_PKG_VERSION"),
                mdbook_inloop::TESTED_MDBOOK.join(", ")
            );
            return ExitCode::SUCCESS;
        }
        [] => {}
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    }
    let mut input = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut input) {
        eprintln!("mdbook-inloop: cannot read mdBook's input: {e}");
        return ExitCode::FAILURE;
    }
    match mdbook_inloop::preprocess(&input) {
        Ok((book, report)) => {
            if let Some(w) = &report.warning {
                eprintln!("mdbook-inloop: warning: {w}");
            }
            if let (Some(files), Some(dir)) = (&report.files, &report.dir) {
                eprintln!(
                    "mdbook-inloop: {} widgets and {} inline figures in {} chapters; {}: {} files written, {} unchanged, {} removed",
                    report.widgets,
                    report.values,
                    report.chapters,
                    dir.display(),
                    files.written,
                    files.unchanged,
                    files.removed
                );
            }
            let mut out = std::io::stdout().lock();
            if out
                .write_all(book.as_bytes())
                .and_then(|_| out.flush())
                .is_err()
            {
                eprintln!("mdbook-inloop: cannot write the book to mdBook");
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("mdbook-inloop: {e}");
            ExitCode::FAILURE
        }
    }
}
