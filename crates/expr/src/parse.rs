//! Tokeniser and recursive-descent parser.

use super::{BinOp, Expr, Func, Node};

/// A formula that could not be parsed: where (1-based character column) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("column {column}: {message}")]
pub struct ParseError {
    /// 1-based character column in the formula where the problem was found.
    pub column: usize,
    /// What went wrong and what was expected.
    pub message: String,
}

/// Longest formula accepted, in characters: far beyond any hand-written flux (the longest
/// built-in is under 100), small enough that the token list stays under 10 MB.
pub const MAX_FORMULA_CHARS: usize = 200_000;
/// Deepest expression tree accepted. Every tree walk (differentiation, simplification,
/// printing, compilation, dropping) recurses once per level, and a level costs at most a
/// few hundred bytes of stack: 2000 levels keep the deepest walk under 1 MB, half of a
/// test thread's 2 MB stack. Each term of a sum, factor of a product and unary sign adds a
/// level (a product of 1000 factors is about 1000 deep).
pub const MAX_DEPTH: usize = 2000;
/// Deepest nesting of parentheses, function calls and unary signs accepted. The parser
/// recurses about five frames per parenthesis, so this is kept well below [`MAX_DEPTH`].
pub const MAX_NESTING: usize = 250;

/// Characters of a formula quoted on each side of an error's column, and the longest
/// token, name or list quoted whole: enough to recognise the place (a line of a terminal),
/// while a message stays bounded for a formula of any length ([`MAX_FORMULA_CHARS`]).
pub const QUOTE_CHARS: usize = 60;

/// The marker of text left out of a quotation.
pub const ELLIPSIS: &str = "...";

/// `text` as quoted in a message: whole if it has at most `max` characters, else its first
/// `max` characters and [`ELLIPSIS`].
pub fn clip(text: &str, max: usize) -> String {
    match text.char_indices().nth(max) {
        None => text.to_string(),
        Some((cut, _)) => format!("{}{ELLIPSIS}", &text[..cut]),
    }
}

/// The line quoted under an error message, and a caret line under it pointing at the
/// 1-based character `column` (one past the end for an error at the end of the text): at
/// most [`QUOTE_CHARS`] characters on each side of the column, with [`ELLIPSIS`] where the
/// text was cut. Tabs and line breaks are shown as spaces so that the caret stays aligned.
///
/// ```
/// use segflux_expr::excerpt;
/// let (line, caret) = excerpt("phi * (1 - phi", 15);
/// assert_eq!(line, "phi * (1 - phi");
/// assert_eq!(caret, "              ^");
/// let long = "x".repeat(1000);
/// let (line, caret) = excerpt(&long, 500);
/// assert_eq!(line.len(), 3 + 121 + 3);
/// assert_eq!(caret.len(), 3 + 61);
/// ```
pub fn excerpt(text: &str, column: usize) -> (String, String) {
    let chars: Vec<char> = text.chars().collect();
    let at = column.saturating_sub(1).min(chars.len());
    let start = at.saturating_sub(QUOTE_CHARS);
    let end = (at + QUOTE_CHARS + 1).min(chars.len());
    let mut line = String::new();
    let mut offset = at - start;
    if start > 0 {
        line += ELLIPSIS;
        offset += ELLIPSIS.len();
    }
    line.extend(
        chars[start..end]
            .iter()
            .map(|&c| if c.is_control() { ' ' } else { c }),
    );
    if end < chars.len() {
        line += ELLIPSIS;
    }
    (line, format!("{}^", " ".repeat(offset)))
}

fn err<T>(column: usize, message: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError {
        column,
        message: message.into(),
    })
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Ident(String),
    Op(char),
    LParen,
    RParen,
    Comma,
    End,
}

impl Tok {
    fn describe(&self) -> String {
        match self {
            Tok::Num(v) => format!("number `{v}`"),
            Tok::Ident(s) => format!("identifier `{}`", clip(s, QUOTE_CHARS)),
            Tok::Op(c) => format!("`{c}`"),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::Comma => "`,`".into(),
            Tok::End => "end of formula".into(),
        }
    }
}

/// Token with its 1-based column.
type Spanned = (Tok, usize);

fn lex(src: &str) -> Result<Vec<Spanned>, ParseError> {
    let n_chars = src.chars().count();
    if n_chars > MAX_FORMULA_CHARS {
        return err(
            MAX_FORMULA_CHARS + 1,
            format!(
                "formula of {n_chars} characters is longer than the limit of {MAX_FORMULA_CHARS}"
            ),
        );
    }
    let chars: Vec<char> = src.chars().collect();
    let mut toks = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let col = i + 1;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit()
            || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = i;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && chars[i] == '.' {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            // A number glued to more number-ish characters (`1.2.3`, `2x`, `1e`) is malformed.
            if i < chars.len() && (chars[i] == '.' || chars[i].is_alphanumeric() || chars[i] == '_')
            {
                let mut j = i;
                while j < chars.len()
                    && (chars[j] == '.' || chars[j].is_alphanumeric() || chars[j] == '_')
                {
                    j += 1;
                }
                let text: String = chars[start..j].iter().collect();
                let text = clip(&text, QUOTE_CHARS);
                return err(
                    col,
                    format!("malformed number `{text}`; expected digits with at most one `.` and an optional exponent like `1e-3` (use `*` to multiply)"),
                );
            }
            let text: String = chars[start..i].iter().collect();
            match text.parse::<f64>() {
                Ok(v) => toks.push((Tok::Num(v), col)),
                Err(_) => {
                    return err(
                        col,
                        format!("malformed number `{}`", clip(&text, QUOTE_CHARS)),
                    )
                }
            }
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            toks.push((Tok::Ident(chars[start..i].iter().collect()), col));
        } else {
            let tok = match c {
                '+' | '-' | '*' | '/' | '^' => Tok::Op(c),
                '(' => Tok::LParen,
                ')' => Tok::RParen,
                ',' => Tok::Comma,
                _ => {
                    return err(
                        col,
                        format!("unexpected character `{c}`; expected a number, identifier, operator or parenthesis"),
                    )
                }
            };
            toks.push((tok, col));
            i += 1;
        }
    }
    toks.push((Tok::End, chars.len() + 1));
    Ok(toks)
}

struct Parser<'a> {
    toks: Vec<Spanned>,
    pos: usize,
    known: &'a [&'a str],
    /// Current nesting of parentheses, calls and unary signs.
    nesting: usize,
}

/// A parsed subexpression with the depth of its tree.
type Parsed = (Expr, usize);

/// Parse a formula. Every identifier that is not a function name or the constant `pi` or
/// `e` must be listed in `known` (a listed name shadows a constant).
///
/// Errors carry the 1-based character column and say what was expected, e.g.
/// `column 1: unknown identifier `gama`; known: phi, gamma`.
pub fn parse(src: &str, known: &[&str]) -> Result<Expr, ParseError> {
    let toks = lex(src)?;
    let mut p = Parser {
        toks,
        pos: 0,
        known,
        nesting: 0,
    };
    let (e, _) = p.expr()?;
    let (tok, col) = p.peek().clone();
    if tok != Tok::End {
        let hint = if tok == Tok::RParen {
            "; no `(` is open here"
        } else {
            "; expected an operator or end of formula"
        };
        return err(col, format!("unexpected {}{hint}", tok.describe()));
    }
    Ok(e)
}

impl Parser<'_> {
    fn peek(&self) -> &Spanned {
        &self.toks[self.pos]
    }

    fn next(&mut self) -> Spanned {
        let t = self.toks[self.pos].clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn expect(&mut self, want: Tok, what: &str) -> Result<(), ParseError> {
        let (tok, col) = self.next();
        if tok == want {
            Ok(())
        } else {
            err(
                col,
                format!("unexpected {}; expected {what}", tok.describe()),
            )
        }
    }

    // expr := term (('+'|'-') term)*
    fn expr(&mut self) -> Result<Parsed, ParseError> {
        let mut acc = self.term()?;
        loop {
            let op = match self.peek().0 {
                Tok::Op('+') => BinOp::Add,
                Tok::Op('-') => BinOp::Sub,
                _ => return Ok(acc),
            };
            let col = self.next().1;
            let rhs = self.term()?;
            acc = bin(op, acc, rhs, col)?;
        }
    }

    // term := unary (('*'|'/') unary)*
    fn term(&mut self) -> Result<Parsed, ParseError> {
        let mut acc = self.unary()?;
        loop {
            let op = match self.peek().0 {
                Tok::Op('*') => BinOp::Mul,
                Tok::Op('/') => BinOp::Div,
                _ => return Ok(acc),
            };
            let col = self.next().1;
            let rhs = self.unary()?;
            acc = bin(op, acc, rhs, col)?;
        }
    }

    /// Enter one level of nesting at `col`, failing beyond [`MAX_NESTING`].
    fn enter(&mut self, col: usize) -> Result<(), ParseError> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return err(
                col,
                format!("parentheses, function calls and unary signs nest deeper than the limit of {MAX_NESTING} levels"),
            );
        }
        Ok(())
    }

    // unary := ('-'|'+') unary | power
    fn unary(&mut self) -> Result<Parsed, ParseError> {
        match self.peek().0 {
            Tok::Op(sign @ ('-' | '+')) => {
                let col = self.next().1;
                self.enter(col)?;
                let (a, d) = self.unary()?;
                self.nesting -= 1;
                if sign == '+' {
                    Ok((a, d))
                } else {
                    Ok((Expr::neg_of(a), deeper(d, col)?))
                }
            }
            _ => self.power(),
        }
    }

    // power := atom ('^' unary)?     (right-associative; `2^-1` allowed)
    fn power(&mut self) -> Result<Parsed, ParseError> {
        let base = self.atom()?;
        if self.peek().0 == Tok::Op('^') {
            let col = self.next().1;
            self.enter(col)?;
            let exp = self.unary()?;
            self.nesting -= 1;
            return bin(BinOp::Pow, base, exp, col);
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Parsed, ParseError> {
        let (tok, col) = self.next();
        match tok {
            Tok::Num(v) => Ok((Expr::num(v), 1)),
            Tok::LParen => {
                self.enter(col)?;
                let e = self.expr()?;
                self.nesting -= 1;
                self.expect(Tok::RParen, "`)` or an operator")?;
                Ok(e)
            }
            Tok::Ident(name) => self.identifier(name, col),
            other => err(
                col,
                format!("unexpected {}; expected an expression", other.describe()),
            ),
        }
    }

    fn identifier(&mut self, name: String, col: usize) -> Result<Parsed, ParseError> {
        let is_call = self.peek().0 == Tok::LParen;
        let quoted = clip(&name, QUOTE_CHARS);
        if is_call {
            if self.known.contains(&name.as_str()) {
                return err(
                    col,
                    format!("`{quoted}` is a variable, not a function; use `*` to multiply"),
                );
            }
            self.next();
            self.enter(col)?;
            if name == "pow" {
                let a = self.expr()?;
                self.expect(
                    Tok::Comma,
                    "`,` (pow takes two arguments: pow(base, exponent))",
                )?;
                let b = self.expr()?;
                self.expect(Tok::RParen, "`)` after the second argument of pow")?;
                self.nesting -= 1;
                return bin(BinOp::Pow, a, b, col);
            }
            let Some(&(_, f)) = Func::ALL.iter().find(|(n, _)| *n == name) else {
                return err(
                    col,
                    format!("unknown function `{quoted}`; known functions: ln, log, exp, sqrt, pow, sin, cos, tanh, abs, sign"),
                );
            };
            let (a, d) = self.expr()?;
            if self.peek().0 == Tok::Comma {
                let c = self.peek().1;
                return err(c, format!("`{name}` takes one argument; expected `)`"));
            }
            self.expect(Tok::RParen, &format!("`)` closing the argument of {name}"))?;
            self.nesting -= 1;
            return Ok((Expr::call(f, a), deeper(d, col)?));
        }
        if self.known.contains(&name.as_str()) {
            return Ok((Expr::new(Node::Var(name)), 1));
        }
        match name.as_str() {
            "pi" => Ok((Expr::num(std::f64::consts::PI), 1)),
            "e" => Ok((Expr::num(std::f64::consts::E), 1)),
            _ if name == "pow" || Func::ALL.iter().any(|(n, _)| *n == name) => {
                err(col, format!("function `{quoted}` must be followed by `(`"))
            }
            _ => err(
                col,
                format!(
                    "unknown identifier `{quoted}`; known: {}",
                    clip(&self.known.join(", "), 2 * QUOTE_CHARS)
                ),
            ),
        }
    }
}

/// Depth of a node above a subtree of depth `d`, failing beyond [`MAX_DEPTH`].
fn deeper(d: usize, col: usize) -> Result<usize, ParseError> {
    if d >= MAX_DEPTH {
        return err(
            col,
            format!("the formula's tree is deeper than the limit of {MAX_DEPTH} levels (each term of a sum, factor of a product, unary sign and function call adds one)"),
        );
    }
    Ok(d + 1)
}

fn bin(op: BinOp, (a, da): Parsed, (b, db): Parsed, col: usize) -> Result<Parsed, ParseError> {
    let d = deeper(da.max(db), col)?;
    Ok((Expr::bin(op, a, b), d))
}
