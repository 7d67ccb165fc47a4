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
//!
//! The expressions (`$(…)`, `if`, `equal` variables) are evaluated in
//! `expr.rs`; the unit tests are in `tests.rs`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::LammpsError;

mod expr;
pub use expr::format_g15;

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

#[cfg(test)]
mod tests;
