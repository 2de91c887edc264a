//! The library crates word their messages in their own terms: field names such as `delta`,
//! `xi_end`, `psi_a`, never command-line flags such as `--delta`. The command line adds its
//! flags in one place (`src/flags.rs`), through each error's `message_with`.
//!
//! The test reads every `.rs` file under `crates/*/src`, lexes it far enough to find its
//! string literals (skipping comments, and the items and module files under
//! `#[cfg(test)]`), and fails on any literal that names a flag.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Library crates (directories under `crates/`) whose strings still name flags, to be
/// reworded by the work that owns them; every other crate is held to the rule now. None
/// today. An entry is removed once its crate is clean (the test says so when that
/// happens); an entry for a crate that does not exist (yet) is allowed.
const PENDING: &[&str] = &[];

/// A flag named in a string literal.
#[derive(Debug, Clone, PartialEq)]
struct Hit {
    /// 1-based line of the literal's start.
    line: usize,
    /// The flag, e.g. `--delta`.
    flag: String,
}

/// A string literal of the source: its 1-based starting line and its (unescaped) text.
#[derive(Debug, Clone, PartialEq)]
struct Literal {
    line: usize,
    text: String,
}

/// What the lexer found in one file: the string literals outside test code, and the
/// modules declared there under `#[cfg(test)]` without a body (`mod tests;`), whose files
/// are test code too.
#[derive(Debug, Default)]
struct Lexed {
    literals: Vec<Literal>,
    test_modules: Vec<String>,
}

/// A token: enough of Rust's lexical grammar to find string literals and attributes.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Punct(char),
    Str(Literal),
}

/// Lex `src` into identifiers, punctuation and string literals (comments, whitespace,
/// numbers, char and byte literals and lifetimes dropped).
fn tokens(src: &str) -> Vec<Tok> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let mut line = 1;
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if ch == '"' {
            let start = line;
            let (text, end, lines) = quoted(&c, i + 1);
            out.push(Tok::Str(Literal { line: start, text }));
            line += lines;
            i = end;
        } else if ch == '\'' {
            // A char literal ('a', '\n', '"') or a lifetime ('a): a lifetime has no
            // closing quote right after its first character.
            if at(i + 1) == '\\' {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3;
            } else {
                i += 1;
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let s = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[s..i].iter().collect();
            let raw = matches!(word.as_str(), "r" | "br" | "cr");
            if raw && (at(i) == '#' || at(i) == '"') {
                let mut hashes = 0;
                while at(i) == '#' {
                    hashes += 1;
                    i += 1;
                }
                if at(i) != '"' {
                    // `r#ident`, a raw identifier.
                    continue;
                }
                i += 1;
                let s = i;
                let start = line;
                loop {
                    if i >= c.len() {
                        break;
                    }
                    if c[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#') {
                        break;
                    }
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
                let text: String = c[s..i.min(c.len())].iter().collect();
                out.push(Tok::Str(Literal { line: start, text }));
                i += 1 + hashes;
            } else if matches!(word.as_str(), "b" | "c") && at(i) == '"' {
                let start = line;
                let (text, end, lines) = quoted(&c, i + 1);
                out.push(Tok::Str(Literal { line: start, text }));
                line += lines;
                i = end;
            } else if word == "b" && at(i) == '\'' {
                i += 1;
                while i < c.len() && c[i] != '\'' {
                    i += if c[i] == '\\' { 2 } else { 1 };
                }
                i += 1;
            } else {
                out.push(Tok::Ident(word));
            }
        } else if ch.is_ascii_digit() {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_' || c[i] == '.') {
                // `1..2` is a range, not a number with two points.
                if c[i] == '.' && at(i + 1) == '.' {
                    break;
                }
                i += 1;
            }
        } else {
            out.push(Tok::Punct(ch));
            i += 1;
        }
    }
    out
}

/// The text of a quoted literal whose body starts at `i`, unescaped (a `\` line
/// continuation drops the newline and the next line's leading whitespace), the index after
/// its closing quote, and the number of newlines it spans.
fn quoted(c: &[char], mut i: usize) -> (String, usize, usize) {
    let mut text = String::new();
    let mut lines = 0;
    while i < c.len() && c[i] != '"' {
        if c[i] == '\\' && i + 1 < c.len() {
            let e = c[i + 1];
            i += 2;
            match e {
                'n' => text.push('\n'),
                't' => text.push('\t'),
                'r' => text.push('\r'),
                '0' => text.push('\0'),
                'x' => {
                    i += 2;
                    text.push('?');
                }
                'u' => {
                    while i < c.len() && c[i] != '}' {
                        i += 1;
                    }
                    i += 1;
                    text.push('?');
                }
                '\n' => {
                    lines += 1;
                    while i < c.len() && c[i].is_whitespace() {
                        if c[i] == '\n' {
                            lines += 1;
                        }
                        i += 1;
                    }
                }
                other => text.push(other),
            }
        } else {
            if c[i] == '\n' {
                lines += 1;
            }
            text.push(c[i]);
            i += 1;
        }
    }
    (text, i + 1, lines)
}

/// The string literals of `src` outside `#[cfg(test)]` items, and the body-less modules
/// declared under `#[cfg(test)]`.
fn lex(src: &str) -> Lexed {
    let t = tokens(src);
    let mut out = Lexed::default();
    let is = |k: usize, want: &Tok| t.get(k) == Some(want);
    let ident = |s: &str| Tok::Ident(s.to_string());
    let mut k = 0;
    while k < t.len() {
        let cfg_test = is(k, &Tok::Punct('#'))
            && is(k + 1, &Tok::Punct('['))
            && is(k + 2, &ident("cfg"))
            && is(k + 3, &Tok::Punct('('))
            && is(k + 4, &ident("test"))
            && is(k + 5, &Tok::Punct(')'))
            && is(k + 6, &Tok::Punct(']'));
        if !cfg_test {
            if let Tok::Str(l) = &t[k] {
                out.literals.push(l.clone());
            }
            k += 1;
            continue;
        }
        // Skip the item the attribute applies to: up to its `;`, or through its braces.
        k += 7;
        let item = k;
        let mut depth = 0usize;
        while k < t.len() {
            match t[k] {
                Tok::Punct('(' | '[') => depth += 1,
                Tok::Punct(')' | ']') => depth = depth.saturating_sub(1),
                Tok::Punct(';') if depth == 0 => {
                    // `mod NAME;`: the module's file is test code.
                    if let (Some(Tok::Ident(m)), Some(Tok::Ident(name))) =
                        (t.get(k - 2), t.get(k - 1))
                    {
                        if m == "mod" && k - 2 >= item {
                            out.test_modules.push(name.clone());
                        }
                    }
                    k += 1;
                    break;
                }
                Tok::Punct('{') if depth == 0 => {
                    let mut braces = 0usize;
                    while k < t.len() {
                        match t[k] {
                            Tok::Punct('{') => braces += 1,
                            Tok::Punct('}') => {
                                braces -= 1;
                                if braces == 0 {
                                    break;
                                }
                            }
                            _ => {}
                        }
                        k += 1;
                    }
                    k += 1;
                    break;
                }
                _ => {}
            }
            k += 1;
        }
    }
    out
}

/// The flags (`--name`) in a text: two hyphens not preceded by a hyphen or an
/// alphanumeric, then a lower-case letter, then letters, digits and hyphens.
fn flags_in(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 2 < c.len() {
        let before_ok = i == 0 || !(c[i - 1] == '-' || c[i - 1].is_alphanumeric());
        if before_ok && c[i] == '-' && c[i + 1] == '-' && c[i + 2].is_ascii_lowercase() {
            let s = i;
            i += 2;
            while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '-') {
                i += 1;
            }
            out.push(c[s..i].iter().collect());
        } else {
            i += 1;
        }
    }
    out
}

/// The directory holding the files of the modules declared in `file` (`lib.rs`, `main.rs`
/// and `mod.rs` declare beside themselves; `a.rs` in `a/`).
fn module_dir(file: &Path) -> PathBuf {
    let parent = file.parent().unwrap_or(Path::new("")).to_path_buf();
    match file.file_name().and_then(|n| n.to_str()) {
        Some("lib.rs" | "main.rs" | "mod.rs") => parent,
        _ => parent.join(file.file_stem().unwrap_or_default()),
    }
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The flags named in the non-test string literals of one crate's `src/`, by file, and the
/// number of literals read.
fn scan_crate(src: &Path) -> (BTreeMap<PathBuf, Vec<Hit>>, usize) {
    let files = rust_files(src);
    let mut lexed: BTreeMap<PathBuf, Lexed> = BTreeMap::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("a source file is UTF-8 text");
        lexed.insert(f.clone(), lex(&text));
    }
    // Files of modules declared under #[cfg(test)], and everything below them.
    let mut test_paths: Vec<PathBuf> = Vec::new();
    for (f, l) in &lexed {
        let dir = module_dir(f);
        for m in &l.test_modules {
            test_paths.push(dir.join(format!("{m}.rs")));
            test_paths.push(dir.join(m));
        }
    }
    let mut hits = BTreeMap::new();
    let mut literals = 0;
    for (f, l) in &lexed {
        if test_paths.iter().any(|t| f.starts_with(t)) {
            continue;
        }
        literals += l.literals.len();
        let h: Vec<Hit> = l
            .literals
            .iter()
            .flat_map(|lit| {
                flags_in(&lit.text).into_iter().map(|flag| Hit {
                    line: lit.line,
                    flag,
                })
            })
            .collect();
        if !h.is_empty() {
            hits.insert(f.clone(), h);
        }
    }
    (hits, literals)
}

#[test]
fn no_library_string_names_a_command_line_flag() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("crates/ is readable")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    crates.sort();
    assert!(crates.len() >= 7, "found only {crates:?}");
    let mut offences = Vec::new();
    let mut clean_but_pending = Vec::new();
    let mut literals = 0;
    for c in &crates {
        let name = c.file_name().unwrap().to_string_lossy().into_owned();
        let (hits, n) = scan_crate(&c.join("src"));
        literals += n;
        let pending = PENDING.contains(&name.as_str());
        if pending && hits.is_empty() {
            clean_but_pending.push(name);
        } else if !pending {
            for (f, hs) in hits {
                for h in hs {
                    let rel = f.strip_prefix(root).unwrap_or(&f).display().to_string();
                    offences.push(format!("{rel}:{}: `{}`", h.line, h.flag));
                }
            }
        }
    }
    // The library crates hold thousands of literals; finding few means the scan is broken.
    assert!(literals > 1000, "only {literals} string literals found");
    assert!(
        offences.is_empty(),
        "library strings that name command-line flags (word them with the field, e.g. \
         `delta`, and let the front end name its flag through `message_with`):\n{}",
        offences.join("\n")
    );
    assert!(
        clean_but_pending.is_empty(),
        "these crates name no flags any more: remove them from PENDING in \
         tests/library_words.rs so that the rule holds them: {clean_but_pending:?}"
    );
}

#[test]
fn the_scan_finds_flags_in_code_and_only_there() {
    let src = r####"
//! "--in-a-doc-comment"
/// A doc comment: "--doc"
fn f() -> &'static str {
    let c = '"'; let l: &'static str = "ok"; // "--line-comment"
    /* "--block" /* "--nested" */ still comment */
    let x = format!("use a larger --delta");
    let y = "a long message \
             --xi-end continued";
    let z = r#"raw "--raw" string"#;
    let w = "not a flag: a--b, ---, -- , --9, \"--quoted\"";
    let v = b"--bytes";
    1..2;
    "end"
}

#[cfg(test)]
mod tests {
    fn g() { let _ = "--in-test"; let _ = '{'; }
}

#[cfg(test)]
mod more;

#[cfg(test)]
fn helper() -> &'static str { "--helper" }

const AFTER: &str = "--after";
"####;
    let l = lex(src);
    let found: Vec<(usize, String)> = l
        .literals
        .iter()
        .flat_map(|x| flags_in(&x.text).into_iter().map(|f| (x.line, f)))
        .collect();
    assert_eq!(
        found,
        vec![
            (7, "--delta".to_string()),
            (8, "--xi-end".to_string()),
            (10, "--raw".to_string()),
            (11, "--quoted".to_string()),
            (12, "--bytes".to_string()),
            (28, "--after".to_string()),
        ]
    );
    assert_eq!(l.test_modules, vec!["more".to_string()]);
    assert_eq!(
        module_dir(Path::new("crates/x/src/lib.rs")),
        Path::new("crates/x/src")
    );
    assert_eq!(
        module_dir(Path::new("crates/x/src/expr.rs")),
        Path::new("crates/x/src/expr")
    );
}

/// The command line writes the fields of the library's messages as its flags, in messages
/// of every crate: generic (value checks, arguments, memory caps, the closed-form engine),
/// riemann, track, fv and plot.
#[test]
fn the_command_line_names_its_flags_in_library_messages() {
    use crate::segflux_err;
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "homogeneous",
                "--flux",
                "cubic",
                "--phi0",
                "1.5",
                "--sr",
                "1",
            ],
            "error: --phi0 = 1.5 must lie strictly inside (0, 1)",
        ),
        (
            &["graded", "--flux", "cubic", "--psi-a", "0", "--sr", "1"],
            "error: --psi-a = 0 must lie strictly inside (0, 1)",
        ),
        (
            &[
                "homogeneous",
                "--flux",
                "cubic",
                "--phi0",
                "0.5",
                "--sr",
                "-1",
            ],
            "error: --sr = -1 must be positive and finite",
        ),
        (
            &[
                "homogeneous",
                "--flux",
                "quartic",
                "--phi0",
                "0.5",
                "--sr",
                "1",
                "--path",
                "closed-form",
            ],
            "only (`--flux cubic`); use the generic engine",
        ),
        (
            &[
                "simulate", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--cells", "100",
                "--xi-end", "-1",
            ],
            "error: --xi-end = -1 is not allowed: it must be >= 0 and finite",
        ),
        (
            &[
                "simulate", "--flux", "cubic", "--phi0", "0.5", "--sr", "1", "--cells", "0",
                "--xi-end", "1",
            ],
            "error: --cells = 0 is not allowed",
        ),
        (
            &[
                "track", "--flux", "cubic", "--psi-a", "0.5", "--sr", "1", "--delta", "0.05",
                "--xi-end", "-1",
            ],
            "error: --xi-end = -1 must be finite and >= 0",
        ),
        (
            &[
                "track", "--flux", "cubic", "--psi-a", "0.5", "--sr", "-1", "--delta", "0.05",
                "--xi-end", "1",
            ],
            "error: --sr = -1 must be positive and finite",
        ),
        (
            &[
                "riemann", "--flux", "cubic", "--left", "0.1", "--right", "1.5", "--sr", "1",
            ],
            "error: --right = 1.5 is not a concentration in [0, 1]",
        ),
        (
            &[
                "plot",
                "homogeneous",
                "--flux",
                "cubic",
                "--phi0",
                "0.5",
                "--out",
                "-",
                "--format",
                "svg,jpg",
            ],
            "error: unknown format `jpg` in --format `svg,jpg`",
        ),
        (
            &[
                "plot",
                "homogeneous",
                "--flux",
                "cubic",
                "--phi0",
                "0.5",
                "--out",
                "-",
                "--width",
                "1cm",
            ],
            "error: --width `1cm` is outside 4 to 60 cm",
        ),
    ];
    for (args, want) in cases {
        let e = segflux_err(args);
        assert!(e.contains(want), "segflux {args:?}: {e}");
        // The library's own spelling of a field never reaches the command line.
        for own in ["psi_a =", "xi_end", "max_steps", "(flux `cubic`)"] {
            assert!(!e.contains(own), "segflux {args:?}: {e}");
        }
    }
}
