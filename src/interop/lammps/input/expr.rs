//! LAMMPS's `equal`-style expressions (in `$(…)`, `if` conditions and
//! `equal` variables) and the `%.15g` their values are written with.

use super::Script;

impl Script {
    /// Evaluate an `equal`-style expression: numbers, `v_NAME`, `PI`,
    /// `+ - * / % ^`, comparisons, `&& || !`, and LAMMPS's math functions.
    pub fn evaluate(&self, text: &str) -> Result<f64, String> {
        let toks = tokens(text)?;
        let mut p = Parser {
            toks: &toks,
            at: 0,
            script: self,
            depth: 0,
        };
        let v = p.or()?;
        if p.at != toks.len() {
            return Err(format!("cannot read `{text}` as an expression"));
        }
        Ok(v)
    }
}

/// A number as LAMMPS's `%.15g` writes it.
pub fn format_g15(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let exp = x.abs().log10().floor() as i32;
    let s = if (-5..15).contains(&exp) {
        let decimals = (14 - exp).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.14e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        let e: i32 = e.parse().unwrap_or(0);
        format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    };
    // Rounding can carry into the next decade (9.99…e-5 → 1e-4).
    if let Ok(v) = s.parse::<f64>() {
        if v.abs().log10().floor() as i32 != exp && exp == -5 {
            return format_g15(v);
        }
    }
    s
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(&'static str),
}

fn tokens(text: &str) -> Result<Vec<Tok>, String> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut k = 0;
    const OPS: &[&str] = &[
        "&&", "||", "==", "!=", "<=", ">=", "<", ">", "+", "-", "*", "/", "%", "^", "(", ")", ",",
        "!",
    ];
    'outer: while k < c.len() {
        if c[k].is_whitespace() {
            k += 1;
            continue;
        }
        if c[k].is_ascii_digit()
            || (c[k] == '.' && c.get(k + 1).is_some_and(|d| d.is_ascii_digit()))
        {
            let start = k;
            while k < c.len() && (c[k].is_ascii_digit() || c[k] == '.') {
                k += 1;
            }
            if k < c.len() && (c[k] == 'e' || c[k] == 'E') {
                let mut j = k + 1;
                if j < c.len() && (c[j] == '+' || c[j] == '-') {
                    j += 1;
                }
                if j < c.len() && c[j].is_ascii_digit() {
                    k = j;
                    while k < c.len() && c[k].is_ascii_digit() {
                        k += 1;
                    }
                }
            }
            let s: String = c[start..k].iter().collect();
            out.push(Tok::Num(
                s.parse().map_err(|_| format!("`{s}` is not a number"))?,
            ));
            continue;
        }
        if c[k].is_ascii_alphabetic() || c[k] == '_' {
            let start = k;
            while k < c.len()
                && (c[k].is_ascii_alphanumeric() || c[k] == '_' || c[k] == '[' || c[k] == ']')
            {
                k += 1;
            }
            out.push(Tok::Name(c[start..k].iter().collect()));
            continue;
        }
        for op in OPS {
            let n = op.chars().count();
            if c[k..].iter().take(n).copied().eq(op.chars()) {
                out.push(Tok::Op(op));
                k += n;
                continue 'outer;
            }
        }
        return Err(format!("`{}` in `{text}`: not part of an expression", c[k]));
    }
    Ok(out)
}

struct Parser<'a> {
    toks: &'a [Tok],
    at: usize,
    script: &'a Script,
    depth: usize,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.at)
    }

    fn eat(&mut self, op: &str) -> bool {
        if matches!(self.peek(), Some(Tok::Op(o)) if *o == op) {
            self.at += 1;
            true
        } else {
            false
        }
    }

    fn binary(
        &mut self,
        ops: &[&'static str],
        next: fn(&mut Self) -> Result<f64, String>,
        apply: fn(&str, f64, f64) -> f64,
    ) -> Result<f64, String> {
        let mut v = next(self)?;
        'again: loop {
            for op in ops {
                if self.eat(op) {
                    let r = next(self)?;
                    v = apply(op, v, r);
                    continue 'again;
                }
            }
            return Ok(v);
        }
    }

    fn or(&mut self) -> Result<f64, String> {
        self.binary(&["||"], Self::and, |_, a, b| {
            f64::from(a != 0.0 || b != 0.0)
        })
    }
    fn and(&mut self) -> Result<f64, String> {
        self.binary(&["&&"], Self::equality, |_, a, b| {
            f64::from(a != 0.0 && b != 0.0)
        })
    }
    fn equality(&mut self) -> Result<f64, String> {
        self.binary(&["==", "!="], Self::compare, |op, a, b| {
            f64::from(if op == "==" { a == b } else { a != b })
        })
    }
    fn compare(&mut self) -> Result<f64, String> {
        self.binary(&["<=", ">=", "<", ">"], Self::sum, |op, a, b| {
            f64::from(match op {
                "<=" => a <= b,
                ">=" => a >= b,
                "<" => a < b,
                _ => a > b,
            })
        })
    }
    fn sum(&mut self) -> Result<f64, String> {
        self.binary(&["+", "-"], Self::product, |op, a, b| {
            if op == "+" {
                a + b
            } else {
                a - b
            }
        })
    }
    fn product(&mut self) -> Result<f64, String> {
        self.binary(&["*", "/", "%"], Self::unary, |op, a, b| match op {
            "*" => a * b,
            "/" => a / b,
            _ => a % b,
        })
    }
    fn unary(&mut self) -> Result<f64, String> {
        if self.eat("-") {
            return Ok(-self.unary()?);
        }
        if self.eat("!") {
            return Ok(f64::from(self.unary()? == 0.0));
        }
        self.power()
    }
    fn power(&mut self) -> Result<f64, String> {
        let base = self.atom()?;
        if self.eat("^") {
            let e = self.unary()?;
            return Ok(base.powf(e));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<f64, String> {
        self.depth += 1;
        if self.depth > 200 {
            return Err("the expression nests too deep".into());
        }
        let t = self.peek().cloned().ok_or("an expression ends too early")?;
        self.at += 1;
        let v = match t {
            Tok::Num(x) => x,
            Tok::Op("(") => {
                let v = self.or()?;
                if !self.eat(")") {
                    return Err("a `(` is not closed".into());
                }
                v
            }
            Tok::Name(n) if n == "PI" => std::f64::consts::PI,
            Tok::Name(n) if n.starts_with("v_") => {
                let name = &n[2..];
                let text = self.script.lookup(name)?;
                text.trim()
                    .parse::<f64>()
                    .or_else(|_| self.script.evaluate(&text))
                    .map_err(|_| format!("variable `{name}` = `{text}` is not a number"))?
            }
            Tok::Name(f) if self.peek() == Some(&Tok::Op("(")) => {
                self.at += 1;
                let mut args = vec![self.or()?];
                while self.eat(",") {
                    args.push(self.or()?);
                }
                if !self.eat(")") {
                    return Err(format!("`{f}(`: its `)` is missing"));
                }
                let one = |g: fn(f64) -> f64| -> Result<f64, String> {
                    match args.as_slice() {
                        [x] => Ok(g(*x)),
                        _ => Err(format!("`{f}` takes one argument")),
                    }
                };
                match f.as_str() {
                    "sqrt" => one(f64::sqrt)?,
                    "exp" => one(f64::exp)?,
                    "ln" => one(f64::ln)?,
                    "log" => one(f64::log10)?,
                    "abs" => one(f64::abs)?,
                    "sin" => one(f64::sin)?,
                    "cos" => one(f64::cos)?,
                    "tan" => one(f64::tan)?,
                    "asin" => one(f64::asin)?,
                    "acos" => one(f64::acos)?,
                    "atan" => one(f64::atan)?,
                    "ceil" => one(f64::ceil)?,
                    "floor" => one(f64::floor)?,
                    "round" => one(f64::round)?,
                    "atan2" if args.len() == 2 => args[0].atan2(args[1]),
                    "ternary" if args.len() == 3 => {
                        if args[0] != 0.0 {
                            args[1]
                        } else {
                            args[2]
                        }
                    }
                    _ => {
                        return Err(format!(
                            "`{f}(…)` is not a function dmp evaluates (or depends on the run)"
                        ))
                    }
                }
            }
            Tok::Name(n) => {
                return Err(format!(
                    "`{n}`: a thermo keyword or compute, which has a value only during a LAMMPS run"
                ))
            }
            Tok::Op(o) => return Err(format!("`{o}` where a value was expected")),
        };
        self.depth -= 1;
        Ok(v)
    }
}
