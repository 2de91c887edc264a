//! The user guide cannot rot: every ` ```sh ` block of `README.md` and `docs/*.md` runs here
//! against the binary just built, and the pages' links must resolve.
//!
//! The rules for writers are at the top of `docs/README.md`; in short:
//! - A page's `sh` blocks run in order, each with `bash -euo pipefail`, in one temporary
//!   working directory per page (files written by one block are there for the next; shell
//!   variables are not). The directory holds symlinks `data`, `fluxes`, `examples` and
//!   `docs` to the repository's, and `segflux` on `PATH` is the binary under test.
//! - Commands whose first word is in [`NOT_RUN`] are shown, not run.
//! - `# expect: TEXT` right after a command: the command's stdout contains TEXT.
//!   `# expect-error: TEXT`: the command fails and its stderr contains TEXT.
//! - Every fence names its language (`sh`, `text`, `python`, `rust`, `ron`, `csv`, `toml`).
//!
//! `python` blocks are run by `python/tests/test_guide.py`; the `rust` block of
//! `docs/library.md` is a doctest (`src/lib.rs`).

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Commands with these first words are shown in `sh` blocks but not run: they build or
/// install the project (`cargo run --release`, `cargo test --workspace`, `cargo install`,
/// `pip install ./python`), which takes minutes and is what CI does around this test.
const NOT_RUN: [&str; 2] = ["cargo", "pip"];

/// The comment that introduces an expectation on the command before it (its stdout).
const EXPECT: &str = "# expect:";
/// The comment that introduces an expected failure (non-zero exit, text in stderr).
const EXPECT_ERROR: &str = "# expect-error:";

/// Fence languages a page may use: `sh` is run here, `python` by the pytest suite, `rust`
/// as a doctest; the others are shown only. A bare fence or another language is refused,
/// so that a block meant to run cannot be skipped by a typo (` ```bash `).
const LANGUAGES: [&str; 7] = ["sh", "text", "python", "rust", "ron", "csv", "toml"];

/// The repository directories every page's working directory links to.
const LINKED_DIRS: [&str; 5] = ["data", "fluxes", "examples", "docs", "mixtures"];

/// A block that runs longer than this is killed and reported. Every command in the guide
/// takes well under 3 s with the debug binary on a loaded 2-core machine (the slowest is
/// `segflux verify --grid ci`); 120 s means a hang, not a slow machine.
const BLOCK_TIMEOUT: Duration = Duration::from_secs(120);

/// How much of a failing block's stdout and stderr the report quotes (the end of each).
const REPORT_TAIL: usize = 3000;

/// What a command's output must show.
#[derive(Debug, Clone, PartialEq)]
enum Expect {
    /// Exit 0 and this text in stdout.
    Stdout(String),
    /// A non-zero exit and this text in stderr.
    Error(String),
}

/// One command of a block: its lines (with continuation lines and heredoc bodies) and what
/// it must show.
#[derive(Debug)]
struct Cmd {
    /// Line number in the page (1-based) of its first line.
    line: usize,
    text: String,
    run: bool,
    expects: Vec<Expect>,
}

/// One ` ```sh ` block.
#[derive(Debug)]
struct Block {
    /// 1-based among the page's `sh` blocks.
    number: usize,
    /// Line number in the page of the opening fence.
    line: usize,
    source: String,
    cmds: Vec<Cmd>,
}

/// A fenced block of any language.
#[derive(Debug)]
struct Fence {
    language: String,
    line: usize,
    body: Vec<(usize, String)>,
}

/// The fenced blocks of a page, or the first malformed fence.
fn fences(page: &str) -> Result<Vec<Fence>, String> {
    let mut out = Vec::new();
    let mut open: Option<Fence> = None;
    for (i, raw) in page.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim_start();
        if let Some(info) = t.strip_prefix("```") {
            match open.take() {
                Some(f) => {
                    if !info.trim().is_empty() {
                        return Err(format!(
                            "line {line}: a fence `{t}` inside the block opened at line {}",
                            f.line
                        ));
                    }
                    out.push(f);
                }
                None => {
                    let language = info.trim().to_string();
                    if !LANGUAGES.contains(&language.as_str()) {
                        return Err(format!(
                            "line {line}: the fence `{t}` must name one of {LANGUAGES:?} \
                             (`sh` runs, `text` is shown only)"
                        ));
                    }
                    open = Some(Fence {
                        language,
                        line,
                        body: Vec::new(),
                    });
                }
            }
        } else if let Some(f) = open.as_mut() {
            f.body.push((line, raw.to_string()));
        }
    }
    match open {
        Some(f) => Err(format!(
            "the block opened at line {} is never closed",
            f.line
        )),
        None => Ok(out),
    }
}

/// The delimiter of a heredoc started on this line (`<<WORD`, `<<'WORD'`, `<<-"WORD"`).
fn heredoc_word(line: &str) -> Option<(String, bool)> {
    let at = line.find("<<")?;
    let rest = &line[at + 2..];
    if rest.starts_with('<') {
        return None; // a here-string `<<<`
    }
    let (rest, dash) = match rest.strip_prefix('-') {
        Some(r) => (r, true),
        None => (rest, false),
    };
    let word: String = rest
        .trim_start()
        .trim_start_matches(['\'', '"'])
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    (!word.is_empty()).then_some((word, dash))
}

/// Split an `sh` block into commands and attach the expectations.
fn commands(body: &[(usize, String)]) -> Result<Vec<Cmd>, String> {
    let mut cmds: Vec<Cmd> = Vec::new();
    // Whether the previous non-blank line ended a command or was one of its expectations.
    let mut after_cmd = false;
    let mut i = 0;
    while i < body.len() {
        let (line, raw) = (&body[i].0, &body[i].1);
        let t = raw.trim();
        i += 1;
        if t.is_empty() {
            after_cmd = false;
            continue;
        }
        let expect = if let Some(x) = t.strip_prefix(EXPECT_ERROR) {
            Some(Expect::Error(x.trim().to_string()))
        } else {
            t.strip_prefix(EXPECT)
                .map(|x| Expect::Stdout(x.trim().to_string()))
        };
        if let Some(e) = expect {
            let (Expect::Stdout(text) | Expect::Error(text)) = &e;
            if text.is_empty() {
                return Err(format!("line {line}: an expectation with no text"));
            }
            let Some(cmd) = cmds.last_mut().filter(|_| after_cmd) else {
                return Err(format!(
                    "line {line}: `{t}` must follow the command it checks directly"
                ));
            };
            if !cmd.run {
                return Err(format!(
                    "line {line}: `{t}` follows a command that is not run (line {})",
                    cmd.line
                ));
            }
            let fails = matches!(e, Expect::Error(_));
            if cmd
                .expects
                .iter()
                .any(|x| matches!(x, Expect::Error(_)) != fails)
            {
                return Err(format!(
                    "line {line}: a command cannot both succeed (`{EXPECT}`) and fail \
                     (`{EXPECT_ERROR}`)"
                ));
            }
            cmd.expects.push(e);
            continue;
        }
        if t.starts_with('#') {
            after_cmd = false;
            continue;
        }
        // A command: its continuation lines and heredoc bodies belong to it.
        let mut text = raw.clone();
        let mut last = raw.clone();
        loop {
            if let Some((word, dash)) = heredoc_word(&last) {
                loop {
                    let Some((_, l)) = body.get(i) else {
                        return Err(format!("line {line}: the heredoc `{word}` is never closed"));
                    };
                    i += 1;
                    text.push('\n');
                    text.push_str(l);
                    let end = if dash { l.trim_start() } else { l.as_str() };
                    if end == word {
                        break;
                    }
                }
            }
            if !last.trim_end().ends_with('\\') {
                break;
            }
            let Some((_, l)) = body.get(i) else {
                return Err(format!(
                    "line {line}: a continuation `\\` at the end of the block"
                ));
            };
            i += 1;
            text.push('\n');
            text.push_str(l);
            last = l.clone();
        }
        let first = t.split_whitespace().next().unwrap_or("");
        cmds.push(Cmd {
            line: *line,
            text,
            run: !NOT_RUN.contains(&first),
            expects: Vec::new(),
        });
        after_cmd = true;
    }
    Ok(cmds)
}

/// The `sh` blocks of a page.
fn sh_blocks(page: &str) -> Result<Vec<Block>, String> {
    let mut out = Vec::new();
    for f in fences(page)?.into_iter().filter(|f| f.language == "sh") {
        let source = f
            .body
            .iter()
            .map(|(_, l)| l.as_str())
            .collect::<Vec<_>>()
            .join("\n");
        let cmds = commands(&f.body)?;
        out.push(Block {
            number: out.len() + 1,
            line: f.line,
            source,
            cmds,
        });
    }
    Ok(out)
}

/// Single-quote a path for bash.
fn quote(p: &Path) -> String {
    format!("'{}'", p.display().to_string().replace('\'', r"'\''"))
}

/// The bash script of a block: commands with expectations write their output to
/// `capture/K.out` (and `.err`, `.status` for expected failures).
fn script(block: &Block, capture: &Path) -> String {
    let mut s = String::new();
    for (k, c) in block.cmds.iter().enumerate() {
        let out = quote(&capture.join(format!("{k}.out")));
        if !c.run {
            let _ = writeln!(s, ": # not run: line {}", c.line);
        } else if c.expects.is_empty() {
            let _ = writeln!(s, "{}", c.text);
        } else if matches!(c.expects[0], Expect::Error(_)) {
            let err = quote(&capture.join(format!("{k}.err")));
            let status = quote(&capture.join(format!("{k}.status")));
            let _ = writeln!(
                s,
                "set +e\n{{\n{}\n}} > {out} 2> {err}\necho $? > {status}\nset -e",
                c.text
            );
        } else {
            let _ = writeln!(s, "{{\n{}\n}} > {out}", c.text);
        }
    }
    s
}

/// The last `n` bytes of a text (on a character boundary).
fn tail(s: &str, n: usize) -> &str {
    let mut at = s.len().saturating_sub(n);
    while !s.is_char_boundary(at) {
        at += 1;
    }
    &s[at..]
}

/// Run one block in `work` with `bin` first on PATH; Err is the report's reason.
fn run_block(block: &Block, work: &Path, bin: &Path, capture: &Path) -> Result<(), String> {
    let _ = fs::remove_dir_all(capture);
    fs::create_dir_all(capture).map_err(|e| format!("cannot create {capture:?}: {e}"))?;
    let file = capture.join("block.sh");
    fs::write(&file, script(block, capture)).map_err(|e| format!("cannot write: {e}"))?;
    let (so, se) = (capture.join("stdout"), capture.join("stderr"));
    let path = std::env::join_paths(std::iter::once(bin.to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .map_err(|e| format!("PATH: {e}"))?;
    let mut cmd = Command::new("bash");
    cmd.args(["-euo", "pipefail"])
        .arg(&file)
        .current_dir(work)
        .env("PATH", path)
        .stdin(Stdio::null())
        .stdout(fs::File::create(&so).map_err(|e| e.to_string())?)
        .stderr(fs::File::create(&se).map_err(|e| e.to_string())?);
    #[cfg(unix)]
    std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
    let mut child = cmd.spawn().map_err(|e| format!("cannot start bash: {e}"))?;
    let start = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().map_err(|e| e.to_string())? {
            break Some(st);
        }
        if start.elapsed() > BLOCK_TIMEOUT {
            // The whole process group: bash and the command it is waiting for.
            let _ = Command::new("kill")
                .args(["-KILL", "--", &format!("-{}", child.id())])
                .status();
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let read = |p: &Path| fs::read_to_string(p).unwrap_or_default();
    let outputs = || {
        format!(
            "--- stdout (end) ---\n{}\n--- stderr (end) ---\n{}",
            tail(&read(&so), REPORT_TAIL),
            tail(&read(&se), REPORT_TAIL)
        )
    };
    match status {
        None => return Err(format!("killed after {BLOCK_TIMEOUT:?}\n{}", outputs())),
        Some(st) if !st.success() => {
            return Err(format!("bash exited with {st}\n{}", outputs()));
        }
        Some(_) => {}
    }
    for (k, c) in block.cmds.iter().enumerate() {
        for e in &c.expects {
            match e {
                Expect::Stdout(text) => {
                    let got = read(&capture.join(format!("{k}.out")));
                    if !got.contains(text.as_str()) {
                        return Err(format!(
                            "the command at line {}: its stdout does not contain `{text}`\n\
                             --- its stdout (end) ---\n{}",
                            c.line,
                            tail(&got, REPORT_TAIL)
                        ));
                    }
                }
                Expect::Error(text) => {
                    let code = read(&capture.join(format!("{k}.status")));
                    let err = read(&capture.join(format!("{k}.err")));
                    if code.trim() == "0" {
                        return Err(format!(
                            "the command at line {} succeeded, but `{EXPECT_ERROR}` says it \
                             fails",
                            c.line
                        ));
                    }
                    if !err.contains(text.as_str()) {
                        return Err(format!(
                            "the command at line {}: its stderr does not contain `{text}`\n\
                             --- its stderr (end) ---\n{}",
                            c.line,
                            tail(&err, REPORT_TAIL)
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

/// A fresh working directory for a page: the repository's directories linked in, and
/// `bin/segflux` linked to the binary under test. Returns (work, bin, capture).
fn sandbox(root: &Path, name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let base = std::env::temp_dir().join(format!("segflux-guide-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&base);
    let (work, bin, capture) = (base.join("work"), base.join("bin"), base.join("capture"));
    fs::create_dir_all(&work).expect("create the page's working directory");
    fs::create_dir_all(&bin).expect("create the bin directory");
    #[cfg(unix)]
    {
        use std::os::unix::fs::symlink;
        for d in LINKED_DIRS {
            symlink(root.join(d), work.join(d)).expect("link a repository directory");
        }
        symlink(env!("CARGO_BIN_EXE_segflux"), bin.join("segflux")).expect("link segflux");
    }
    (work, bin, capture)
}

/// The pages of the guide: README.md, then docs/*.md by name.
fn pages(root: &Path) -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = fs::read_dir(root.join("docs"))
        .expect("docs/ exists")
        .map(|e| e.expect("a docs/ entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    std::iter::once(root.join("README.md"))
        .chain(docs)
        .collect()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The page's path for reports, relative to the repository.
fn shown(root: &Path, page: &Path) -> String {
    page.strip_prefix(root)
        .unwrap_or(page)
        .display()
        .to_string()
}

/// Run every `sh` block of one page; the report of its first failure.
fn run_page(root: &Path, page: &Path) -> Result<usize, String> {
    let name = shown(root, page);
    let text = fs::read_to_string(page).map_err(|e| format!("{name}: {e}"))?;
    let blocks = sh_blocks(&text).map_err(|e| format!("{name}: {e}"))?;
    let slug = name.replace(['/', '.'], "-");
    let (work, bin, capture) = sandbox(root, &slug);
    let start = Instant::now();
    for b in &blocks {
        if let Err(why) = run_block(b, &work, &bin, &capture) {
            return Err(format!(
                "{name}, sh block {} (line {}): {why}\n--- the block ---\n{}\n\
                 (working directory kept: {})",
                b.number,
                b.line,
                b.source,
                work.display()
            ));
        }
    }
    // Shown with `--nocapture`: where the guide's time goes.
    eprintln!(
        "{name}: {} sh blocks in {:.2} s",
        blocks.len(),
        start.elapsed().as_secs_f64()
    );
    let _ = fs::remove_dir_all(work.parent().expect("the sandbox's base"));
    Ok(blocks.len())
}

#[test]
fn every_sh_block_of_the_guide_runs() {
    let root = root();
    let mut failures = Vec::new();
    let mut blocks = 0;
    for page in pages(&root) {
        match run_page(&root, &page) {
            Ok(n) => blocks += n,
            Err(report) => failures.push(report),
        }
    }
    assert!(
        failures.is_empty(),
        "{} page(s) of the guide failed:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
    // The README's tour and at least one block per task page.
    assert!(
        blocks >= 20,
        "only {blocks} sh blocks found: is the guide there?"
    );
}

/// Markdown links `[..](target)` outside code blocks, with their line numbers.
fn links(page: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut in_code = false;
    for (i, l) in page.lines().enumerate() {
        if l.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        let mut rest = l;
        while let Some(at) = rest.find("](") {
            let after = &rest[at + 2..];
            let Some(end) = after.find(')') else { break };
            out.push((i + 1, after[..end].to_string()));
            rest = &after[end..];
        }
    }
    out
}

/// The anchors GitHub gives a page's headings: lower case, spaces to `-`, punctuation
/// other than `-` and `_` dropped.
fn anchors(page: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_code = false;
    for l in page.lines() {
        if l.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code || !l.starts_with('#') {
            continue;
        }
        let title = l.trim_start_matches('#').trim();
        let slug: String = title
            .to_lowercase()
            .chars()
            .filter_map(|c| match c {
                ' ' => Some('-'),
                c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                _ => None,
            })
            .collect();
        out.push(slug);
    }
    out
}

#[test]
fn anchors_follow_github() {
    let a = anchors("# Two engines\n### 2. Section 6.3, psi_A = 0.374.\n## Below psi_A*: the x\n");
    assert_eq!(
        a,
        [
            "two-engines",
            "2-section-63-psi_a--0374",
            "below-psi_a-the-x"
        ]
    );
}

#[test]
fn the_guide_links_resolve_and_the_contents_list_every_page() {
    let root = root();
    let mut bad = Vec::new();
    for page in pages(&root) {
        let text = fs::read_to_string(&page).expect("read a page");
        let dir = page.parent().expect("a page's directory");
        for (line, target) in links(&text) {
            if target.starts_with("http://") || target.starts_with("https://") {
                continue;
            }
            let (file, anchor) = match target.split_once('#') {
                Some((f, a)) => (f, Some(a)),
                None => (target.as_str(), None),
            };
            let path = if file.is_empty() {
                page.clone()
            } else {
                dir.join(file)
            };
            let here = format!("{}:{line}: `{target}`", shown(&root, &page));
            if !path.exists() {
                bad.push(format!("{here} does not exist"));
                continue;
            }
            if let Some(anchor) = anchor.filter(|_| path.extension().is_some_and(|x| x == "md")) {
                let target_text = fs::read_to_string(&path).expect("read a linked page");
                if !anchors(&target_text).iter().any(|a| a == anchor) {
                    bad.push(format!("{here}: no heading has the anchor `{anchor}`"));
                }
            }
        }
    }
    let contents = fs::read_to_string(root.join("docs/README.md")).expect("docs/README.md");
    let listed: Vec<String> = links(&contents).into_iter().map(|(_, t)| t).collect();
    for page in pages(&root).iter().skip(1) {
        let name = page
            .file_name()
            .expect("a file name")
            .to_string_lossy()
            .to_string();
        if name != "README.md" && !listed.iter().any(|t| t.split('#').next() == Some(&name)) {
            bad.push(format!("docs/README.md does not list docs/{name}"));
        }
    }
    let readme = fs::read_to_string(root.join("README.md")).expect("README.md");
    for page in pages(&root).iter().skip(1) {
        let rel = shown(&root, page);
        if !readme.contains(&format!("]({rel})")) {
            bad.push(format!("README.md does not link to {rel}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn the_readme_keeps_the_two_commands() {
    let readme = fs::read_to_string(root().join("README.md")).expect("README.md");
    for cmd in [
        "cargo run --release -- analyse --flux cubic --set gamma=0.9",
        "cargo test --workspace",
    ] {
        assert!(
            readme.lines().any(|l| l == cmd),
            "README.md must keep the line `{cmd}` (CI runs the test command)"
        );
    }
}

/// Parse and run one synthetic block in a scratch directory.
fn try_block(source: &str) -> Result<(), String> {
    let body: Vec<(usize, String)> = source
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.to_string()))
        .collect();
    let block = Block {
        number: 1,
        line: 0,
        source: source.to_string(),
        cmds: commands(&body)?,
    };
    let (work, bin, capture) = sandbox(&root(), "self-test");
    let r = run_block(&block, &work, &bin, &capture);
    let _ = fs::remove_dir_all(work.parent().expect("the sandbox's base"));
    r
}

/// The runner itself: what passes, what fails and with which reason. These run in one
/// test because they share the scratch directory.
#[test]
fn the_guide_runner_catches_what_it_should() {
    // Expectations on stdout, continuation lines, heredocs, files kept between commands.
    try_block(
        "echo 'phi_c = 1°  0.5555' \\\n  | cat\n# expect: phi_c = 1°  0.5555\n\
         cat > f.ron <<'RON'\n(a: 1)\nRON\ncat f.ron   # trailing comment\n# expect: (a: 1)",
    )
    .expect("a passing block passes");
    // The segflux on PATH is the binary under test.
    try_block("segflux --version\n# expect: segflux").expect("segflux is on PATH");
    // `cargo` lines are not run.
    try_block("cargo no-such-subcommand-at-all").expect("cargo lines are skipped");
    // A failing command fails the block, with its stderr in the report.
    let e = try_block("echo before\nsh -c 'echo broken >&2; exit 3'").unwrap_err();
    assert!(e.contains("exited") && e.contains("broken"), "{e}");
    // A missing text fails, quoting what was printed.
    let e = try_block("echo hello\n# expect: goodbye").unwrap_err();
    assert!(
        e.contains("line 1") && e.contains("goodbye") && e.contains("hello"),
        "{e}"
    );
    // An expected failure: the exit and the stderr are both checked.
    try_block("segflux graded --flux cubic --psi-a 1.5 --sr 0.5\n# expect-error: --psi-a = 1.5")
        .expect("an expected error passes");
    let e = try_block("echo fine\n# expect-error: anything").unwrap_err();
    assert!(e.contains("succeeded"), "{e}");
    let e = try_block("sh -c 'echo other >&2; exit 1'\n# expect-error: wanted").unwrap_err();
    assert!(e.contains("wanted") && e.contains("other"), "{e}");
    // Malformed expectations are refused, not ignored.
    let e = try_block("echo a\n\n# expect: a").unwrap_err();
    assert!(e.contains("must follow"), "{e}");
    let e = try_block("cargo build\n# expect: Finished").unwrap_err();
    assert!(e.contains("not run"), "{e}");
    let e = try_block("echo a\n# expect:").unwrap_err();
    assert!(e.contains("no text"), "{e}");
}

#[test]
fn fences_must_name_a_known_language() {
    assert!(fences("```\nsegflux verify\n```\n")
        .unwrap_err()
        .contains("must name"));
    assert!(fences("```bash\nls\n```\n")
        .unwrap_err()
        .contains("must name"));
    assert!(fences("```sh\nls\n").unwrap_err().contains("never closed"));
    let f = fences("text\n```sh\nls\n```\n```python\nx = 1\n```\n").expect("valid fences");
    assert_eq!(f.len(), 2);
    assert_eq!((f[0].language.as_str(), f[0].line), ("sh", 2));
    assert_eq!(f[1].body, vec![(6, "x = 1".to_string())]);
}
