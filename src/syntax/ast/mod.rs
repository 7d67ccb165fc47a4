//! The abstract syntax tree of a `.dmp` file. Every node has a [`Span`].

use super::Span;

mod expr;
pub use expr::*;

/// A name as written, with where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it stands.
    pub span: Span,
}

/// One parsed file.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    /// Top-level items in source order (their order carries no meaning).
    pub items: Vec<Item>,
}

/// A top-level item.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// `import "path"`.
    Import(Import),
    /// `scene name { … }`.
    Scene(Named),
    /// `param name = expr`.
    Param(Binding),
    /// `field name = expr`: a field over position and time.
    Field(Binding),
    /// `type name { … }`.
    Type(TypeDecl),
    /// `component name(params) { … }`.
    Component(Component),
    /// A statement at the top level.
    Stmt(Stmt),
}

/// `import "path"`.
#[derive(Debug, Clone, PartialEq)]
pub struct Import {
    /// The path as written, relative to the importing file.
    pub path: String,
    /// Span of the path string.
    pub span: Span,
}

/// A named entry block such as `scene s { … }` or `sensor f { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Named {
    /// Its name.
    pub name: Ident,
    /// Its entries.
    pub body: Body,
    /// The whole statement.
    pub span: Span,
}

/// `name = expr` (param, let, or an assignment entry).
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    /// The bound name.
    pub name: Ident,
    /// The bound expression.
    pub value: Expr,
    /// The whole binding.
    pub span: Span,
}

/// `type name { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeDecl {
    /// Type name.
    pub name: Ident,
    /// Its properties (empty when the body is omitted).
    pub body: Body,
    /// The whole declaration.
    pub span: Span,
}

/// `component name(a, b = default) { statements }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Component name.
    pub name: Ident,
    /// Formal parameters in order.
    pub params: Vec<ComponentParam>,
    /// Body statements.
    pub body: Vec<Stmt>,
    /// The whole declaration.
    pub span: Span,
}

/// A formal parameter of a component.
#[derive(Debug, Clone, PartialEq)]
pub struct ComponentParam {
    /// Its name.
    pub name: Ident,
    /// Its default value, if any.
    pub default: Option<Expr>,
}

/// A statement: something that may stand at the top level or inside a
/// component, group or loop body.
#[derive(Debug, Clone, PartialEq)]
pub enum Stmt {
    /// `let name = expr`.
    Let(Binding),
    /// `place comp(args) as path transforms…`.
    Place(Place),
    /// `for i in a..b { … }`.
    For(ForLoop),
    /// `group name { … }` or `group name = selection`.
    Group(GroupStmt),
    /// `line name { … }`, `ring name { … }`, ….
    Generator(Generator),
    /// `bond …`, `angle …`, `pair …`, `fix …`.
    Interaction(Interaction),
    /// `sensor name { … }`.
    Sensor(Named),
    /// `network name { … }`.
    Network(Network),
    /// `switch path on|off at t` or `… when cond`.
    Switch(Switch),
    /// `drive path.key = expr`.
    Drive(Drive),
    /// `stop when lhs cmp rhs [for T]`.
    Stop(Stop),
    /// `transition NAME from A to B when property cmp value { … }`.
    Transition(Box<Transition>),
    /// `experiment name { … }`.
    Experiment(Named),
}

/// `network name { entries…; trained "file" }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Network {
    /// Its name.
    pub name: Ident,
    /// Its entries (`layer …`, `normalize …`), without the `trained` clauses.
    pub body: Body,
    /// Every `trained "…"` clause, in source order (more than one is an
    /// error the model reports).
    pub trained: Vec<Trained>,
    /// The whole statement.
    pub span: Span,
}

/// `trained "file"`: the file of a network's trained weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Trained {
    /// The path as written, unescaped, relative to the file holding it.
    pub path: String,
    /// The string, quotes included.
    pub path_span: Span,
    /// The whole clause, from `trained` to the closing quote: the bytes the
    /// scene's hash leaves out.
    pub span: Span,
}

impl File {
    /// Every `trained "…"` clause of the file's networks, at any depth
    /// (inside components, groups and loops too), in source order.
    pub fn trained_clauses(&self) -> Vec<&Trained> {
        fn walk<'a>(stmts: impl Iterator<Item = &'a Stmt>, out: &mut Vec<&'a Trained>) {
            for s in stmts {
                match s {
                    Stmt::Network(n) => out.extend(&n.trained),
                    Stmt::For(f) => walk(f.body.iter(), out),
                    Stmt::Group(GroupStmt {
                        content: GroupContent::Body(b),
                        ..
                    }) => walk(b.iter(), out),
                    _ => {}
                }
            }
        }
        let mut out = Vec::new();
        for item in &self.items {
            match item {
                Item::Stmt(s) => walk(std::iter::once(s), &mut out),
                Item::Component(c) => walk(c.body.iter(), &mut out),
                _ => {}
            }
        }
        out.sort_by_key(|t| t.span.start);
        out
    }
}

/// `place comp(args) as path transforms…`.
#[derive(Debug, Clone, PartialEq)]
pub struct Place {
    /// The component placed.
    pub component: Ident,
    /// Actual arguments.
    pub args: Vec<CallArg>,
    /// Instance path (`cilia.up[i]`).
    pub instance: Path,
    /// Transforms applied left to right to the component's coordinates.
    pub transforms: Vec<Transform>,
    /// The whole statement.
    pub span: Span,
}

/// A placement transform.
#[derive(Debug, Clone, PartialEq)]
pub enum Transform {
    /// `at v` or `translate v`: add a vector.
    Translate(Expr),
    /// `rotate angle [about axis]`: rotate about the origin.
    Rotate {
        /// The angle.
        angle: Expr,
        /// The axis (3-D only).
        axis: Option<Expr>,
        /// Span of the clause.
        span: Span,
    },
    /// `mirror x|y|z`: negate that coordinate.
    Mirror {
        /// 0, 1 or 2.
        axis: usize,
        /// Span of the clause.
        span: Span,
    },
}

/// `for var in start..end { … }` (end excluded).
#[derive(Debug, Clone, PartialEq)]
pub struct ForLoop {
    /// Loop variable.
    pub var: Ident,
    /// First value.
    pub start: Expr,
    /// One past the last value.
    pub end: Expr,
    /// Body statements.
    pub body: Vec<Stmt>,
    /// The whole loop.
    pub span: Span,
}

/// `group name { … }` or `group name = selection`.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupStmt {
    /// Group name.
    pub name: Ident,
    /// Namespace body or selection.
    pub content: GroupContent,
    /// The whole statement.
    pub span: Span,
}

/// What a group statement holds.
#[derive(Debug, Clone, PartialEq)]
pub enum GroupContent {
    /// Statements whose particles join the group.
    Body(Vec<Stmt>),
    /// A selection expression (`a + b - c`).
    Select(Expr),
}

/// `kind name { … }` for a geometry generator.
#[derive(Debug, Clone, PartialEq)]
pub struct Generator {
    /// `particle`, `line`, `polyline`, `ring`, `rect` or `disk`.
    pub kind: Ident,
    /// The generated group's name.
    pub name: Ident,
    /// Its properties.
    pub body: Body,
    /// The whole statement.
    pub span: Span,
}

/// `bond|angle|pair|fix style [name] [clause] [{ … }]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Interaction {
    /// `bond`, `angle`, `pair` or `fix`.
    pub kind: Ident,
    /// Style (`rigid`, `harmonic`, `soft`, `tether`, …).
    pub style: Ident,
    /// Optional name (used by switches and reports).
    pub name: Option<Ident>,
    /// Properties; an inline `along`/`between`/`on` clause is stored as the
    /// first property.
    pub body: Body,
    /// The whole statement.
    pub span: Span,
}

/// `switch target on|off at t` / `when lhs cmp rhs`.
#[derive(Debug, Clone, PartialEq)]
pub struct Switch {
    /// The interaction(s) switched.
    pub target: Path,
    /// `true` for `on`.
    pub on: bool,
    /// When.
    pub trigger: Trigger,
    /// The whole statement.
    pub span: Span,
}

/// `drive path.key = expr`: a parameter of the interactions `path` names,
/// set during the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// The interaction path and, as its last field, the parameter's key.
    pub target: Path,
    /// The value, read at every force evaluation.
    pub value: Expr,
    /// `smooth TAU`: the parameter follows the value with this time
    /// constant.
    pub smooth: Option<Expr>,
    /// The whole statement.
    pub span: Span,
}

/// `stop when CONDITION [for T]`: the run ends when the condition has
/// held for T.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// What must hold.
    pub condition: StopCondition,
    /// How long it must hold.
    pub hold: Option<Expr>,
    /// The whole statement.
    pub span: Span,
}

/// The condition of a `stop when`.
#[derive(Debug, Clone, PartialEq)]
pub enum StopCondition {
    /// `lhs cmp rhs`.
    Compare {
        /// Left side.
        lhs: Expr,
        /// Comparison.
        cmp: Compare,
        /// Right side.
        rhs: Expr,
    },
    /// `decided [EXPERIMENT]`: the experiment's outcome sensor lies in one
    /// of its regions.
    Decided {
        /// The `decided` keyword (and the name, if any).
        span: Span,
        /// The experiment named, if any.
        experiment: Option<Ident>,
    },
}

/// `transition NAME from A to B when lhs cmp rhs { bond harmonic { … } }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition {
    /// Its name.
    pub name: Ident,
    /// Type the particles leave.
    pub from: Ident,
    /// Type they take.
    pub to: Ident,
    /// The property read (a plain name).
    pub lhs: Expr,
    /// Comparison.
    pub cmp: Compare,
    /// Threshold.
    pub rhs: Expr,
    /// Options (bonds formed on switching).
    pub body: Option<Body>,
    /// The whole statement.
    pub span: Span,
}

/// When a switch fires.
#[derive(Debug, Clone, PartialEq)]
pub enum Trigger {
    /// At a time.
    At(Expr),
    /// When a comparison becomes true.
    When {
        /// Left side.
        lhs: Expr,
        /// Comparison operator.
        cmp: Compare,
        /// Right side.
        rhs: Expr,
    },
}

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Compare {
    /// `<`
    Less,
    /// `<=`
    LessEq,
    /// `>`
    Greater,
    /// `>=`
    GreaterEq,
}

impl Compare {
    /// Whether `a op b` holds.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Compare::Less => a < b,
            Compare::LessEq => a <= b,
            Compare::Greater => a > b,
            Compare::GreaterEq => a >= b,
        }
    }

    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            Compare::Less => "<",
            Compare::LessEq => "<=",
            Compare::Greater => ">",
            Compare::GreaterEq => ">=",
        }
    }
}

/// The entries of an entry block.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Entries in source order.
    pub entries: Vec<Entry>,
    /// The braces and everything between (or the statement head when the
    /// body was omitted).
    pub span: Span,
}

/// One entry of a body.
#[derive(Debug, Clone, PartialEq)]
pub enum Entry {
    /// `key arg, arg`.
    Property(Property),
    /// `name = expr`.
    Assign(Binding),
    /// `key [name] { … }`.
    Block(Block),
}

/// `key arg, arg`.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// The key.
    pub key: Ident,
    /// Its arguments (possibly none: a flag).
    pub args: Vec<Arg>,
    /// The whole entry.
    pub span: Span,
}

/// A property argument.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// An expression.
    Expr(Expr),
    /// `a .. b`.
    Range(Expr, Expr, Span),
}

impl Arg {
    /// Where the argument stands.
    pub fn span(&self) -> Span {
        match self {
            Arg::Expr(e) => e.span,
            Arg::Range(_, _, s) => *s,
        }
    }
}

/// A nested block entry `key [name] { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// The key (`layer`, `population`, `training`).
    pub kind: Ident,
    /// Optional name.
    pub name: Option<Ident>,
    /// Its entries.
    pub body: Body,
    /// The whole entry.
    pub span: Span,
}
