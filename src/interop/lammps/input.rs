//! LAMMPS input scripts: the commands, with LAMMPS's own reading rules.
//!
//! A line ending in `&` continues on the next; `#` outside quotes starts a
//! comment; `$x`, `${name}` and `$(expression)` outside quotes are replaced
//! by variables' values (an `equal`-style one evaluated and written with 15
//! significant digits, as LAMMPS does); quotes group words. The reader runs
//! the commands that shape the text itself: `variable` (index, loop, string,
//! equal, internal, atom and the rest kept for substitution), `include`
//! (relative to the script's folder, as LAMMPS run there would find it),
//! `if "…" then "…" … elif … else …`, and `-var NAME VALUE` given to it.
//! Every other command comes out as a [`Command`] with its file and line.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::LammpsError;

/// One command of the script, its variables substituted.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// The file it was read from (as given or as `include` named it).
    pub file: String,
    /// Its first line.
    pub line: usize,
    /// Its words: the command name first, quotes removed.
    pub words: Vec<String>,
}

impl Command {
    /// The command as one line of text.
    pub fn text(&self) -> String {
        self.words.join(" ")
    }

    /// `file:line`.
    pub fn at(&self) -> String {
        format!("{}:{}", self.file, self.line)
    }

    /// An error at this command.
    pub fn error(&self, message: impl Into<String>) -> LammpsError {
        LammpsError::Input {
            file: self.file.clone(),
            line: self.line,
            message: message.into(),
            help: None,
        }
    }
}

/// A variable of the script.
#[derive(Debug, Clone, PartialEq)]
enum Var {
    /// `index`, `loop`, `string`, `world`, … : the current text.
    Text(String),
    /// `equal`: an expression evaluated on use.
    Equal(String),
    /// `atom`, `vector`, … : per-atom or run-time values dmp cannot use.
    Deferred(String),
}

/// The script read: its commands in order.
#[derive(Debug, Clone, Default)]
pub struct Script {
    /// Commands in the order LAMMPS runs them.
    pub commands: Vec<Command>,
    vars: BTreeMap<String, Var>,
}

const MAX_INCLUDES: usize = 32;

impl Script {
    /// Read the script at `path` with `-var` values `vars`.
    pub fn read(path: &Path, vars: &[(String, Vec<String>)]) -> Result<Script, LammpsError> {
        let mut s = Script::default();
        for (k, v) in vars {
            s.vars
                .insert(k.clone(), Var::Text(v.first().cloned().unwrap_or_default()));
        }
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        s.file(path, &path.display().to_string(), &dir, 0)?;
        Ok(s)
    }

    /// Read script text (for tests): `name` in messages, includes relative
    /// to `dir`.
    pub fn read_text(name: &str, text: &str, dir: &Path) -> Result<Script, LammpsError> {
        let mut s = Script::default();
        s.text(name, text, dir, 0)?;
        Ok(s)
    }

    /// The value of variable `name` as text, if it has one now.
    pub fn variable(&self, name: &str) -> Option<String> {
        match self.vars.get(name)? {
            Var::Text(t) => Some(t.clone()),
            Var::Equal(e) => self.evaluate(e).ok().map(format_g15),
            Var::Deferred(_) => None,
        }
    }

    fn file(
        &mut self,
        path: &Path,
        name: &str,
        dir: &Path,
        depth: usize,
    ) -> Result<(), LammpsError> {
        let text = std::fs::read_to_string(path).map_err(|source| LammpsError::Io {
            path: path.display().to_string(),
            source,
        })?;
        self.text(name, &text, dir, depth)
    }

    fn text(
        &mut self,
        name: &str,
        text: &str,
        dir: &Path,
        depth: usize,
    ) -> Result<(), LammpsError> {
        let raw: Vec<&str> = text.lines().collect();
        let mut k = 0;
        while k < raw.len() {
            let first = k + 1;
            let mut line = raw[k].to_string();
            while line.trim_end().ends_with('&') && k + 1 < raw.len() {
                let t = line.trim_end();
                line = format!("{} {}", &t[..t.len() - 1], raw[k + 1]);
                k += 1;
            }
            k += 1;
            self.one(name, first, &line, dir, depth)?;
        }
        Ok(())
    }

    /// Run one line: substitute, split, then the reader's own commands or
    /// keep it.
    fn one(
        &mut self,
        file: &str,
        line: usize,
        text: &str,
        dir: &Path,
        depth: usize,
    ) -> Result<(), LammpsError> {
        let err = |message: String| LammpsError::Input {
            file: file.to_string(),
            line,
            message,
            help: None,
        };
        let text = strip_comment(text);
        let text = self.substitute(&text).map_err(err)?;
        let words = split_words(&text).map_err(err)?;
        let Some(cmd) = words.first() else {
            return Ok(());
        };
        match cmd.as_str() {
            "variable" => self.variable_command(&words).map_err(err),
            "include" => {
                let Some(f) = words.get(1) else {
                    return Err(err("`include` names no file".into()));
                };
                if depth >= MAX_INCLUDES {
                    return Err(err(format!(
                        "`include {f}`: more than {MAX_INCLUDES} nested includes"
                    )));
                }
                let p: PathBuf = dir.join(f);
                self.file(&p, f, dir, depth + 1)
            }
            "if" => {
                for c in self.if_branch(&words).map_err(err)? {
                    self.one(file, line, &c, dir, depth)?;
                }
                Ok(())
            }
            _ => {
                self.commands.push(Command {
                    file: file.to_string(),
                    line,
                    words,
                });
                Ok(())
            }
        }
    }

    fn variable_command(&mut self, w: &[String]) -> Result<(), String> {
        let (Some(name), Some(style)) = (w.get(1), w.get(2)) else {
            return Err("`variable NAME STYLE VALUE…`".into());
        };
        let args = &w[3.min(w.len())..];
        match style.as_str() {
            "delete" => {
                self.vars.remove(name);
            }
            // As in LAMMPS, an index, loop, world or universe variable that
            // exists (given with -var) is not redefined.
            "index" | "loop" | "world" | "universe" | "uloop" => {
                if !self.vars.contains_key(name) {
                    let first = match style.as_str() {
                        "loop" | "uloop" => {
                            if args.len() >= 2 && args[1] != "pad" {
                                args[0].clone()
                            } else {
                                "1".into()
                            }
                        }
                        _ => args.first().cloned().ok_or("no value")?,
                    };
                    self.vars.insert(name.clone(), Var::Text(first));
                }
            }
            "string" | "getenv" | "file" | "format" => {
                self.vars.insert(
                    name.clone(),
                    Var::Text(args.first().cloned().unwrap_or_default()),
                );
            }
            "equal" => {
                self.vars.insert(name.clone(), Var::Equal(args.join(" ")));
            }
            "internal" => {
                self.vars.insert(
                    name.clone(),
                    Var::Text(args.first().cloned().unwrap_or_default()),
                );
            }
            _ => {
                self.vars
                    .insert(name.clone(), Var::Deferred(args.join(" ")));
            }
        }
        Ok(())
    }

    /// The commands of the branch an `if` takes.
    fn if_branch(&self, w: &[String]) -> Result<Vec<String>, String> {
        let mut k = 1;
        loop {
            let cond = w.get(k).ok_or("`if` without a condition")?;
            let cond = self.substitute(cond)?;
            let yes = self.evaluate(&cond)? != 0.0;
            if w.get(k + 1).map(String::as_str) != Some("then") && k == 1 {
                return Err("`if \"condition\" then \"command\" …`".into());
            }
            let mut j = k + 2;
            let mut cmds = Vec::new();
            while j < w.len() && w[j] != "elif" && w[j] != "else" {
                cmds.push(w[j].clone());
                j += 1;
            }
            if yes {
                return Ok(cmds);
            }
            match w.get(j).map(String::as_str) {
                Some("elif") => k = j + 1,
                Some("else") => return Ok(w[j + 1..].to_vec()),
                _ => return Ok(Vec::new()),
            }
        }
    }

    /// Replace `$x`, `${name}` and `$(expr)` outside quotes.
    fn substitute(&self, text: &str) -> Result<String, String> {
        let mut out = String::new();
        let chars: Vec<char> = text.chars().collect();
        let mut quote: Option<char> = None;
        let mut k = 0;
        while k < chars.len() {
            let c = chars[k];
            if let Some(q) = quote {
                if c == q {
                    quote = None;
                }
                out.push(c);
                k += 1;
                continue;
            }
            if c == '"' || c == '\'' {
                quote = Some(c);
                out.push(c);
                k += 1;
                continue;
            }
            if c != '$' {
                out.push(c);
                k += 1;
                continue;
            }
            let (value, next) = match chars.get(k + 1) {
                Some('{') => {
                    let end = chars[k + 2..]
                        .iter()
                        .position(|&x| x == '}')
                        .ok_or("`${` without its `}`")?;
                    let name: String = chars[k + 2..k + 2 + end].iter().collect();
                    (self.lookup(&name)?, k + 3 + end)
                }
                Some('(') => {
                    let mut depth = 0;
                    let mut end = None;
                    for (j, &x) in chars.iter().enumerate().skip(k + 1) {
                        match x {
                            '(' => depth += 1,
                            ')' => {
                                depth -= 1;
                                if depth == 0 {
                                    end = Some(j);
                                    break;
                                }
                            }
                            _ => {}
                        }
                    }
                    let end = end.ok_or("`$(` without its `)`")?;
                    let expr: String = chars[k + 2..end].iter().collect();
                    (format_g15(self.evaluate(&expr)?), end + 1)
                }
                Some(&x) => (self.lookup(&x.to_string())?, k + 2),
                None => return Err("a `$` at the end of the line".into()),
            };
            out.push_str(&value);
            k = next;
        }
        Ok(out)
    }

    fn lookup(&self, name: &str) -> Result<String, String> {
        match self.vars.get(name) {
            Some(Var::Text(t)) => Ok(t.clone()),
            Some(Var::Equal(e)) => self
                .evaluate(e)
                .map(format_g15)
                .map_err(|m| format!("variable `{name}` = `{e}`: {m}")),
            Some(Var::Deferred(e)) => Err(format!(
                "variable `{name}` (`{e}`) has a value only during a LAMMPS run"
            )),
            None => Err(format!("variable `{name}` is not defined")),
        }
    }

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

/// The line without its comment (`#` outside quotes).
fn strip_comment(line: &str) -> String {
    let mut quote = None;
    for (k, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '"' || c == '\'' => quote = Some(c),
            None if c == '#' => return line[..k].to_string(),
            None => {}
        }
    }
    line.to_string()
}

/// Words split at white space, a quoted run one word without its quotes.
fn split_words(line: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut in_word = false;
    for c in line.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '"' || c == '\'' => {
                quote = Some(c);
                in_word = true;
            }
            None if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut cur));
                    in_word = false;
                }
            }
            None => {
                cur.push(c);
                in_word = true;
            }
        }
    }
    if quote.is_some() {
        return Err("a quote is not closed".into());
    }
    if in_word {
        words.push(cur);
    }
    Ok(words)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn script(text: &str) -> Script {
        Script::read_text("in.test", text, Path::new(".")).expect("reads")
    }

    #[test]
    fn variables_quotes_comments_and_continuations() {
        let s = script(
            "variable a index 2e-6   # a comment\n\
             variable b equal v_a*2\n\
             variable c string hello\n\
             pair_style soft ${a}\n\
             pair_coeff * * $(v_b*1e6) ${a} &\n   # not this\n\
             print \"${c} # not a comment\"\n\
             neigh_modify every 1 &\n  exclude type 1 2\n",
        );
        let w: Vec<String> = s.commands.iter().map(Command::text).collect();
        assert_eq!(w[0], "pair_style soft 2e-6");
        assert_eq!(w[1], "pair_coeff * * 4 2e-6");
        assert_eq!(s.commands[1].line, 5);
        // Quotes are kept from substitution and grouped.
        assert_eq!(s.commands[2].words, vec!["print", "${c} # not a comment"]);
        assert_eq!(w[3], "neigh_modify every 1 exclude type 1 2");
        assert_eq!(s.commands[3].line, 8);
        assert_eq!(s.variable("b").as_deref(), Some("4e-06"));
    }

    #[test]
    fn command_line_values_win_over_index_variables() {
        let mut s = Script::default();
        s.vars.insert("pert".into(), Var::Text("1e-15".into()));
        s.text(
            "in",
            "variable pert index 0.0\nvariable id index 955\nif \"${pert} != 0.0\" then \"group p id ${id}\" \"displace_atoms p move ${pert} 0 0 units box\" else \"print none\"\n",
            Path::new("."),
            0,
        )
        .expect("reads");
        let w: Vec<String> = s.commands.iter().map(Command::text).collect();
        assert_eq!(
            w,
            vec![
                "group p id 955",
                "displace_atoms p move 1e-15 0 0 units box"
            ]
        );
        let s = script("variable pert index 0.0\nif \"${pert} != 0.0\" then \"group p id 1\" else \"print none\"\n");
        assert_eq!(s.commands[0].text(), "print none");
    }

    #[test]
    fn expressions_as_lammps_writes_them() {
        let s = script("variable x equal 3\n");
        assert_eq!(s.evaluate("2^3 + v_x*(1-4)/2").unwrap(), 8.0 - 4.5);
        assert_eq!(s.evaluate("sqrt(4) > 1 && !(0)").unwrap(), 1.0);
        assert!(s
            .evaluate("step*2")
            .unwrap_err()
            .contains("during a LAMMPS run"));
        assert_eq!(format_g15(1e-15), "1e-15");
        assert_eq!(format_g15(0.1 + 0.2), "0.3");
        assert_eq!(format_g15(123456.5), "123456.5");
        assert_eq!(format_g15(2.0 / 3.0), "0.666666666666667");
        assert_eq!(format_g15(6.02214076e23), "6.02214076e+23");
    }

    #[test]
    fn an_unknown_variable_is_an_error_at_its_line() {
        let e = Script::read_text("in.x", "units si\npair_style soft ${rc}\n", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("in.x:2:") && e.contains("`rc` is not defined"),
            "{e}"
        );
    }
}
