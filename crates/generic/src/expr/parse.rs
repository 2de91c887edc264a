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
            Tok::Ident(s) => format!("identifier `{s}`"),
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
                return err(
                    col,
                    format!("malformed number `{text}`; expected digits with at most one `.` and an optional exponent like `1e-3` (use `*` to multiply)"),
                );
            }
            let text: String = chars[start..i].iter().collect();
            match text.parse::<f64>() {
                Ok(v) => toks.push((Tok::Num(v), col)),
                Err(_) => return err(col, format!("malformed number `{text}`")),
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
}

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
    };
    let e = p.expr()?;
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
    fn expr(&mut self) -> Result<Expr, ParseError> {
        let mut acc = self.term()?;
        loop {
            let op = match self.peek().0 {
                Tok::Op('+') => BinOp::Add,
                Tok::Op('-') => BinOp::Sub,
                _ => return Ok(acc),
            };
            self.next();
            let rhs = self.term()?;
            acc = Expr::bin(op, acc, rhs);
        }
    }

    // term := unary (('*'|'/') unary)*
    fn term(&mut self) -> Result<Expr, ParseError> {
        let mut acc = self.unary()?;
        loop {
            let op = match self.peek().0 {
                Tok::Op('*') => BinOp::Mul,
                Tok::Op('/') => BinOp::Div,
                _ => return Ok(acc),
            };
            self.next();
            let rhs = self.unary()?;
            acc = Expr::bin(op, acc, rhs);
        }
    }

    // unary := ('-'|'+') unary | power
    fn unary(&mut self) -> Result<Expr, ParseError> {
        match self.peek().0 {
            Tok::Op('-') => {
                self.next();
                Ok(Expr::neg_of(self.unary()?))
            }
            Tok::Op('+') => {
                self.next();
                self.unary()
            }
            _ => self.power(),
        }
    }

    // power := atom ('^' unary)?     (right-associative; `2^-1` allowed)
    fn power(&mut self) -> Result<Expr, ParseError> {
        let base = self.atom()?;
        if self.peek().0 == Tok::Op('^') {
            self.next();
            let exp = self.unary()?;
            return Ok(Expr::bin(BinOp::Pow, base, exp));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, ParseError> {
        let (tok, col) = self.next();
        match tok {
            Tok::Num(v) => Ok(Expr::num(v)),
            Tok::LParen => {
                let e = self.expr()?;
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

    fn identifier(&mut self, name: String, col: usize) -> Result<Expr, ParseError> {
        let is_call = self.peek().0 == Tok::LParen;
        if is_call {
            if self.known.contains(&name.as_str()) {
                return err(
                    col,
                    format!("`{name}` is a variable, not a function; use `*` to multiply"),
                );
            }
            self.next();
            if name == "pow" {
                let a = self.expr()?;
                self.expect(
                    Tok::Comma,
                    "`,` (pow takes two arguments: pow(base, exponent))",
                )?;
                let b = self.expr()?;
                self.expect(Tok::RParen, "`)` after the second argument of pow")?;
                return Ok(Expr::bin(BinOp::Pow, a, b));
            }
            let Some(&(_, f)) = Func::ALL.iter().find(|(n, _)| *n == name) else {
                return err(
                    col,
                    format!("unknown function `{name}`; known functions: ln, log, exp, sqrt, pow, sin, cos, tanh, abs, sign"),
                );
            };
            let a = self.expr()?;
            if self.peek().0 == Tok::Comma {
                let c = self.peek().1;
                return err(c, format!("`{name}` takes one argument; expected `)`"));
            }
            self.expect(Tok::RParen, &format!("`)` closing the argument of {name}"))?;
            return Ok(Expr::call(f, a));
        }
        if self.known.contains(&name.as_str()) {
            return Ok(Expr::new(Node::Var(name)));
        }
        match name.as_str() {
            "pi" => Ok(Expr::num(std::f64::consts::PI)),
            "e" => Ok(Expr::num(std::f64::consts::E)),
            _ if name == "pow" || Func::ALL.iter().any(|(n, _)| *n == name) => {
                err(col, format!("function `{name}` must be followed by `(`"))
            }
            _ => err(
                col,
                format!(
                    "unknown identifier `{name}`; known: {}",
                    self.known.join(", ")
                ),
            ),
        }
    }
}
