//! Running the crate's binaries from a test: the command line, the run, and what its exit
//! status and messages must be.

use std::path::Path;
use std::process::{Command, Output, Stdio};

/// A small search configuration (tests use short schedules).
pub const QUICK_SEARCH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/quick-search.json");

/// A command line written as one string: its words, split on white space.
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// `line`'s words, then `--config` and the quick search (a path that may hold spaces, so it is
/// never split).
pub fn quick(line: &str) -> Vec<&str> {
    let mut args = words(line);
    args.extend(["--config", QUICK_SEARCH]);
    args
}

/// Runs `bin` in `dir` with no standard input.
pub fn run(bin: &str, args: &[&str], dir: &Path) -> Output {
    Command::new(bin)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("the binary runs")
}

/// Runs `eqln` in `dir`.
pub fn eqln(args: &[&str], dir: &Path) -> Output {
    run(env!("CARGO_BIN_EXE_eqln"), args, dir)
}

/// Runs `eqln-export` in `dir`.
pub fn eqln_export(args: &[&str], dir: &Path) -> Output {
    run(env!("CARGO_BIN_EXE_eqln-export"), args, dir)
}

/// A run that succeeded: its standard output.
pub fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "the run failed: {}\n{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Exit status 1 (not a panic's 101 or an abort's 134) and the error text.
pub fn refused(out: &Output) -> String {
    let text = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(!text.contains("panicked"), "{text}");
    text
}

/// Refused the way `eqln` reports an error: status 1 and one `eqln: error: ` message.
pub fn err(out: &Output) -> String {
    let text = refused(out);
    assert!(text.starts_with("eqln: error: "), "{text}");
    text
}

/// A value the command line itself refuses (clap: status 2, the flag and the allowed values).
pub fn usage_err(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let text = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(text.starts_with("error: "), "{text}");
    text
}

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Training on `csv`, whose columns are `g`, `t` and `f`, then `rest`'s words. The file name is
/// kept whole, so it may hold anything.
pub fn train_csv<'a>(csv: &'a str, rest: &'a str) -> Vec<&'a str> {
    let mut args = vec!["train", "--csv", csv];
    args.extend(words("--params g --time t --outputs f"));
    args.extend(words(rest));
    args
}
