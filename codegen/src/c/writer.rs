//! The one place C text is laid out: lines at the current indentation, `{ … }` blocks,
//! statements whose long expressions continue on further lines, comments, and the storage
//! class of top-level definitions.

/// Where a statement's expression continues on the next line.
const LINE: usize = 96;

/// Spaces per indentation level.
const INDENT: usize = 4;

/// The storage class of a top-level definition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    /// None: external linkage (the definitions of a `.c` file).
    External,
    /// `static`: private to the translation unit (helpers of a `.c` file).
    Static,
    /// `static inline`: every definition of a header-only file.
    StaticInline,
}

impl Storage {
    /// The prefix written before a definition (empty or ending in a space).
    pub fn prefix(self) -> &'static str {
        match self {
            Storage::External => "",
            Storage::Static => "static ",
            Storage::StaticInline => "static inline ",
        }
    }
}

/// Builds C source text.
#[derive(Debug, Default)]
pub struct CWriter {
    out: String,
    depth: usize,
}

impl CWriter {
    /// An empty file.
    pub fn new() -> CWriter {
        CWriter::default()
    }

    /// One line at the current indentation (an empty `text` is an empty line).
    pub fn line(&mut self, text: &str) {
        if !text.is_empty() {
            self.out.push_str(&" ".repeat(self.depth * INDENT));
            self.out.push_str(text);
        }
        self.out.push('\n');
    }

    /// An empty line.
    pub fn blank(&mut self) {
        self.out.push('\n');
    }

    /// `/* text */` on one line.
    pub fn comment(&mut self, text: &str) {
        self.line(&format!("/* {text} */"));
    }

    /// `head {`, then one level deeper until [`CWriter::close`].
    pub fn open(&mut self, head: &str) {
        self.line(&format!("{head} {{"));
        self.depth += 1;
    }

    /// A bare `{` that opens a nested scope.
    pub fn open_scope(&mut self) {
        self.line("{");
        self.depth += 1;
    }

    /// `}` one level up.
    pub fn close(&mut self) {
        self.close_with("");
    }

    /// `}` followed by `tail` (`} name;` of a `typedef struct`).
    pub fn close_with(&mut self, tail: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.line(&format!("}}{tail}"));
    }

    /// A top-level definition's first line with its storage class: `storage head {`.
    pub fn open_definition(&mut self, storage: Storage, head: &str) {
        self.open(&format!("{}{head}", storage.prefix()));
    }

    /// A top-level definition: its comment, `storage head {`, what `body` writes, `}` and an
    /// empty line.
    pub fn definition<E>(
        &mut self,
        comment: &str,
        storage: Storage,
        head: &str,
        body: impl FnOnce(&mut CWriter) -> Result<(), E>,
    ) -> Result<(), E> {
        if !comment.is_empty() {
            self.comment(comment);
        }
        self.open_definition(storage, head);
        body(self)?;
        self.close();
        self.blank();
        Ok(())
    }

    /// `head part₀ part₁ …;` with the parts separated by spaces; a part that would pass
    /// column [`LINE`] starts a continuation line, indented one level past the end of `head`.
    /// The parts are the terms of an expression with their operators (`"+ 2.0 * v3"`), so a
    /// line only ever breaks before an operator.
    pub fn statement(&mut self, head: &str, parts: &[String]) {
        let start = self.depth * INDENT + head.len() + 1;
        let mut text = format!("{head} ");
        let mut width = start;
        for (i, part) in parts.iter().enumerate() {
            if i > 0 {
                if width + 1 + part.len() > LINE {
                    text.push('\n');
                    text.push_str(&" ".repeat(start + INDENT));
                    width = start + INDENT;
                } else {
                    text.push(' ');
                    width += 1;
                }
            }
            text.push_str(part);
            width += part.len();
        }
        text.push(';');
        self.line(&text);
    }

    /// The built-in math source with `storage` on its top-level functions: the source is
    /// written with `static` on each of them, the only top-level lines that begin with it.
    pub fn builtin_math(&mut self, text: &str, storage: Storage) {
        for line in text.lines() {
            match line.strip_prefix("static ") {
                Some(rest) if storage != Storage::Static => {
                    self.out.push_str(storage.prefix());
                    self.out.push_str(rest);
                }
                _ => self.out.push_str(line),
            }
            self.out.push('\n');
        }
    }

    /// The text written so far.
    pub fn finish(self) -> String {
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_indent_their_lines_and_empty_lines_stay_empty() {
        let mut w = CWriter::new();
        w.open_definition(Storage::StaticInline, "int f(void)");
        w.line("int i;");
        w.open("for (i = 0; i < 2; i++)");
        w.line("");
        w.line("return i;");
        w.close();
        w.close();
        w.open("typedef struct s");
        w.line("double s[1];");
        w.close_with(" s;");
        assert_eq!(
            w.finish(),
            "static inline int f(void) {\n    int i;\n    for (i = 0; i < 2; i++) {\n\n        \
             return i;\n    }\n}\ntypedef struct s {\n    double s[1];\n} s;\n"
        );
    }

    #[test]
    fn short_statements_stay_on_one_line() {
        let mut w = CWriter::new();
        w.open("void f(void)");
        w.statement("const double v0 =", &["0.5".into(), "+ 2.0 * t".into()]);
        w.close();
        assert_eq!(
            w.finish(),
            "void f(void) {\n    const double v0 = 0.5 + 2.0 * t;\n}\n"
        );
    }

    #[test]
    fn long_statements_break_before_an_operator() {
        let mut w = CWriter::new();
        w.open("void f(void)");
        let parts: Vec<String> = (0..8)
            .map(|i| format!("{}0.123456789012345 * v{i}", if i == 0 { "" } else { "+ " }))
            .collect();
        w.statement("const double v9 =", &parts);
        w.close();
        let text = w.finish();
        for line in text.lines() {
            assert!(line.len() <= LINE + 1, "{line:?} is {} wide", line.len());
        }
        let body: Vec<&str> = text.lines().skip(1).collect();
        assert!(body[0].starts_with("    const double v9 = 0.123456789012345 * v0 + "));
        // Continued one level past `    const double v9 = `.
        let continued = format!("{}+ 0.123456789012345 * v", " ".repeat(26));
        assert!(body[1].starts_with(&continued), "{text}");
        assert!(body[body.len() - 2].ends_with(';'));
    }

    #[test]
    fn builtin_math_gets_the_storage_class_only_on_top_level_functions() {
        let text = "static double f(double x) {\n    static const double t[1] = {1.0};\n    \
                    return t[0] * x;\n}\n";
        let mut w = CWriter::new();
        w.builtin_math(text, Storage::StaticInline);
        assert_eq!(
            w.finish(),
            "static inline double f(double x) {\n    static const double t[1] = {1.0};\n    \
             return t[0] * x;\n}\n"
        );
        let mut w = CWriter::new();
        w.builtin_math(text, Storage::Static);
        assert_eq!(w.finish(), text);
    }
}
