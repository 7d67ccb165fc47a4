//! The script reader's and the expressions' unit tests.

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
