//! What the user sees besides results: notes on stderr and progress bars, both silent with
//! `--quiet`; bars are drawn only when stderr is a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

pub struct Ui {
    quiet: bool,
    terminal: bool,
}

impl Ui {
    pub fn new(quiet: bool) -> Ui {
        Ui {
            quiet,
            terminal: std::io::stderr().is_terminal(),
        }
    }

    /// A one-line note on stderr (assumptions made, files written).
    pub fn note(&self, message: impl AsRef<str>) {
        if !self.quiet {
            say(message.as_ref());
        }
    }

    /// A warning on stderr, shown even with `--quiet` (something of the user's was changed).
    pub fn warn(&self, message: impl AsRef<str>) {
        say(&format!("warning: {}", message.as_ref()));
    }

    /// A progress sink for library stages.
    #[allow(dead_code)] // used by the long-running commands
    pub fn progress(&self) -> Bar {
        let bar = if self.quiet || !self.terminal {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
            b.set_style(
                ProgressStyle::with_template("{prefix:>12} [{bar:30}] {pos}/{len} {msg} ({eta})")
                    .unwrap()
                    .progress_chars("=> "),
            );
            b
        };
        Bar { bar }
    }
}

/// One line on stderr. A reader that went away (`tactile ... 2>&1 | head -1`) must not stop the
/// work, so a failed write is dropped: `eprintln!` panics there, and the outputs were never
/// written.
pub fn say(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

pub struct Bar {
    bar: ProgressBar,
}

impl progress::Progress for Bar {
    fn start(&self, stage: &str, total: u64) {
        self.bar.reset();
        self.bar.set_prefix(stage.to_string());
        self.bar.set_length(total);
        self.bar.set_position(0);
    }
    fn advance(&self, n: u64) {
        self.bar.inc(n);
    }
    fn message(&self, message: &str) {
        self.bar.set_message(message.to_string());
    }
    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// `n` and the noun, plural unless `n` is 1 ("1 page", "2 pages"), for the nouns of the notes
/// and reports (page, island, mesh, part...): "-es" after s, sh, ch and x, else "-s".
pub fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else if ["s", "sh", "ch", "x"].iter().any(|e| noun.ends_with(e)) {
        format!("{n} {noun}es")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::counted;

    #[test]
    fn counts_of_one_are_singular_and_others_plural() {
        assert_eq!(counted(1, "page"), "1 page");
        assert_eq!(counted(0, "page"), "0 pages");
        assert_eq!(counted(2, "cut edge"), "2 cut edges");
        assert_eq!(counted(1, "mesh"), "1 mesh");
        assert_eq!(counted(3, "mesh"), "3 meshes");
        assert_eq!(counted(12, "box"), "12 boxes");
    }
}
