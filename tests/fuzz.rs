//! No input makes dmp panic: random text, token soup, and random edits of
//! the shipped scenes go through the parser and the builder, which must
//! answer with a model or diagnostics.

use proptest::prelude::*;

fn check(name: &str, text: &str) {
    // Either outcome is fine; a panic fails the property.
    if let Ok(src) = dmp::model::load_str(name, text) {
        let _ = src.nominal();
        let _ = src.build(&dmp::model::Realization {
            seed: Some(1),
            run_index: Some(0),
            population: None,
        });
        let _ = src.hash();
    }
}

const TOKENS: &[&str] = &[
    "scene",
    "s",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ",",
    ";",
    "\n",
    "=",
    "..",
    ".",
    "*",
    "+",
    "-",
    "/",
    "^",
    "+-",
    "%",
    "param",
    "type",
    "component",
    "place",
    "as",
    "at",
    "rotate",
    "mirror",
    "y",
    "for",
    "i",
    "in",
    "group",
    "line",
    "ring",
    "rect",
    "disk",
    "particle",
    "polyline",
    "bond",
    "angle",
    "pair",
    "fix",
    "sensor",
    "network",
    "layer",
    "switch",
    "off",
    "on",
    "when",
    "experiment",
    "population",
    "training",
    "import",
    "\"x.dmp\"",
    "let",
    "along",
    "between",
    "dimension",
    "2",
    "3",
    "timestep",
    "1",
    "us",
    "um",
    "0",
    "-1",
    "1e400",
    "N/m",
    "kg",
    "mass",
    "count",
    "spacing",
    "from",
    "to",
    "direction",
    "diameter",
    "k",
    "theta0",
    "A",
    "rc",
    "exclude",
    "bonded",
    "record",
    "of",
    "every",
    "frames",
    "size",
    "activation",
    "logistic",
    "uniform(",
    "normal(",
    "sqrt(",
    "nearest(",
    "type(",
    "all",
    "x",
    "stem[0]",
    "c.*.r",
    "true",
    "frozen",
    "steps",
    "duration",
    "1 s",
];

fn scenes() -> Vec<(String, String)> {
    let mut out = vec![];
    for entry in std::fs::read_dir("scenes").unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "dmp") {
            out.push((
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            ));
        }
    }
    out.sort();
    out
}

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize, usize),
    Duplicate(usize, usize),
    Insert(usize, usize),
    Swap(usize, usize),
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut b: Vec<char> = text.chars().collect();
    for e in edits {
        let n = b.len().max(1);
        match *e {
            Edit::Delete(at, len) => {
                let at = at % n;
                let end = (at + len % 40).min(b.len());
                b.drain(at.min(b.len())..end);
            }
            Edit::Duplicate(at, len) => {
                let at = at % n;
                let end = (at + len % 80).min(b.len());
                let piece: Vec<char> = b[at.min(b.len())..end].to_vec();
                let pos = end.min(b.len());
                b.splice(pos..pos, piece);
            }
            Edit::Insert(at, tok) => {
                let at = (at % n).min(b.len());
                let t: Vec<char> = format!(" {} ", TOKENS[tok % TOKENS.len()])
                    .chars()
                    .collect();
                b.splice(at..at, t);
            }
            Edit::Swap(a, c) => {
                if !b.is_empty() {
                    let (a, c) = (a % b.len(), c % b.len());
                    b.swap(a, c);
                }
            }
        }
    }
    b.into_iter().collect()
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Delete(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Duplicate(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Insert(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap(a, b)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("DMP_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "[ -~\n\t{}()µ°±·]{0,300}") {
        check("fuzz.dmp", &text);
    }

    #[test]
    fn token_soup_never_panics(tokens in proptest::collection::vec(0..TOKENS.len(), 0..120)) {
        let text: Vec<&str> = tokens.iter().map(|&t| TOKENS[t]).collect();
        check("fuzz.dmp", &text.join(" "));
    }

    #[test]
    fn edited_scenes_never_panic(which in any::<usize>(), edits in proptest::collection::vec(edit(), 1..6)) {
        let scenes = scenes();
        let (name, text) = &scenes[which % scenes.len()];
        check(name, &apply(text, &edits));
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let text = format!(
        "scene s {{ dimension 2; timestep 1 us }}\nparam x = {}1{}",
        "(".repeat(100_000),
        ")".repeat(100_000)
    );
    let Err(err) = dmp::model::load_str("deep.dmp", &text) else {
        panic!("a 100 000-deep expression was accepted")
    };
    assert_eq!(err.1[0].code.as_str(), "dmp::syntax::nesting");
}
