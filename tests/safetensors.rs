//! The shipped networks written as safetensors are read by the
//! `safetensors` package and, run in NumPy from that file alone, give
//! dmp's outputs (within 1e-12 relative). Needs the interop Python
//! environment (`.ci/run` makes it; `DMP_INTEROP_REQUIRED=1` there).

use std::path::{Path, PathBuf};
use std::process::Command;

fn interop_python() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("DMP_INTEROP_PYTHON") {
        return Some(PathBuf::from(p));
    }
    let p = Path::new("target/interop-venv/bin/python");
    p.is_file().then(|| p.to_path_buf())
}

#[test]
fn shipped_networks_run_from_their_safetensors_in_numpy_as_in_dmp() {
    let required = std::env::var_os("DMP_INTEROP_REQUIRED").is_some_and(|v| v != "0");
    let Some(python) = interop_python().filter(|p| p.is_file()) else {
        assert!(
            !required,
            "DMP_INTEROP_REQUIRED is set but no interop Python was found"
        );
        println!("note: skipped: no interop Python environment (run .ci/run)");
        return;
    };
    let dir = std::env::temp_dir().join(format!("dmp-safetensors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in [
        "sorter_case1.network.json",
        "peristalsis.policy.json",
        "chemotaxis.policy.json",
    ] {
        let t = dmp::io::network::load(&Path::new("scenes").join(name)).expect("loads");
        let file = dir.join(format!("{name}.safetensors"));
        dmp::io::safetensors::save(&t, &file).unwrap();
        // Inputs across and beyond the normalisation's range, deterministic.
        let n = t.mlp.sizes[0];
        let inputs: Vec<Vec<f64>> = (0..8)
            .map(|k| {
                (0..n)
                    .map(|i| {
                        let (lo, hi) = (t.inputs.min[i], t.inputs.max[i]);
                        let a = ((k * 7 + i * 3) % 11) as f64 / 10.0 * 1.2 - 0.1;
                        lo + a * (hi - lo)
                    })
                    .collect()
            })
            .collect();
        let outputs: Vec<Vec<f64>> = inputs.iter().map(|x| t.predict(x)).collect();
        let cases = dir.join(format!("{name}.cases.json"));
        let json = serde_json::json!({ "inputs": inputs, "outputs": outputs });
        std::fs::write(&cases, serde_json::to_vec(&json).unwrap()).unwrap();
        let out = Command::new(&python)
            .arg("tests/interop/read_network.py")
            .arg(&file)
            .arg(&cases)
            .output()
            .expect("python runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        println!("{stdout}");
        assert!(
            out.status.success(),
            "{name}: {stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(stdout.contains("reproduced"), "{stdout}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
