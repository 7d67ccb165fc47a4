//! A trained network as safetensors (Hugging Face's tensor file: an 8-byte
//! little-endian header length, a JSON header naming each tensor's dtype,
//! shape and byte range, then the raw little-endian data), so that PyTorch,
//! JAX or NumPy can load the weights dmp learnt without reading its JSON.
//!
//! Tensors, all F64: `layers.L.weight` (`sizes[L] × sizes[L-1]`, row-major,
//! L = 1 … for the layers after the input), `layers.L.bias`, and for an
//! Elman layer `layers.L.recurrent` (`sizes[L] × sizes[L]`); the input
//! normalisation `inputs.min`, `inputs.max` (and `targets.min`,
//! `targets.max`), and a Gaussian policy's `policy.log_std`. The
//! `__metadata__` holds the network's name, the scene hash, the layer sizes
//! and activations, and how a policy acts.

use std::fmt::Write as _;

use crate::neural::policy::ActionDistribution;
use crate::neural::Trained;

/// The tensors of `t`, in file order: name, shape, values.
fn tensors(t: &Trained) -> Vec<(String, Vec<usize>, &[f64])> {
    let m = &t.mlp;
    let mut out: Vec<(String, Vec<usize>, &[f64])> = Vec::new();
    for l in 1..m.sizes.len() {
        let (rows, cols) = (m.sizes[l], m.sizes[l - 1]);
        out.push((
            format!("layers.{l}.weight"),
            vec![rows, cols],
            &m.weights[l - 1],
        ));
        out.push((format!("layers.{l}.bias"), vec![rows], &m.biases[l - 1]));
        if let Some(u) = m.recurrent.get(l - 1).filter(|u| !u.is_empty()) {
            out.push((format!("layers.{l}.recurrent"), vec![rows, rows], u));
        }
    }
    for (name, mm) in [("inputs", &t.inputs), ("targets", &t.targets)] {
        out.push((format!("{name}.min"), vec![mm.min.len()], &mm.min));
        out.push((format!("{name}.max"), vec![mm.max.len()], &mm.max));
    }
    if let Some(ActionDistribution::Gaussian { log_std }) = &t.policy {
        out.push(("policy.log_std".into(), vec![log_std.len()], log_std));
    }
    out
}

/// `t` as the bytes of a `.safetensors` file.
pub fn encode(t: &Trained) -> Vec<u8> {
    let tensors = tensors(t);
    let quote = |s: &str| serde_json::Value::String(s.to_string()).to_string();
    let activations: Vec<String> = t
        .mlp
        .activations
        .iter()
        .map(|a| format!("{a:?}").to_lowercase())
        .collect();
    let sizes: Vec<String> = t.mlp.sizes.iter().map(|s| s.to_string()).collect();
    let acts = match &t.policy {
        None => "not a policy",
        Some(ActionDistribution::Bernoulli) => "bernoulli: each output the probability of on",
        Some(ActionDistribution::Gaussian { .. }) => {
            "gaussian: normal about each output, sd exp(policy.log_std)"
        }
    };
    let mut header = String::from("{\"__metadata__\":{");
    let meta = [
        ("format", "dmp network"),
        ("name", t.name.as_str()),
        ("scene_hash", t.scene_hash.as_str()),
        ("sizes", &sizes.join(",")),
        ("activations", &activations.join(",")),
        ("policy", acts),
    ];
    for (k, (key, value)) in meta.iter().enumerate() {
        let comma = if k == 0 { "" } else { "," };
        let _ = write!(header, "{comma}{}:{}", quote(key), quote(value));
    }
    header.push('}');
    let mut offset = 0usize;
    for (name, shape, values) in &tensors {
        let end = offset + 8 * values.len();
        let shape: Vec<String> = shape.iter().map(|s| s.to_string()).collect();
        let _ = write!(
            header,
            ",{}:{{\"dtype\":\"F64\",\"shape\":[{}],\"data_offsets\":[{offset},{end}]}}",
            quote(name),
            shape.join(",")
        );
        offset = end;
    }
    header.push('}');
    // Pad the header with spaces so the data starts 8-byte aligned.
    while (8 + header.len()) % 8 != 0 {
        header.push(' ');
    }
    let mut bytes = Vec::with_capacity(8 + header.len() + offset);
    bytes.extend_from_slice(&(header.len() as u64).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for (_, _, values) in &tensors {
        for v in values.iter() {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    bytes
}

/// Write `t` to `path` as safetensors, atomically.
pub fn save(t: &Trained, path: &std::path::Path) -> std::io::Result<()> {
    super::atomic::write(path, &encode(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Activation;
    use crate::neural::{MinMax, Mlp};

    #[test]
    fn the_header_names_every_tensor_at_its_bytes() {
        let t = Trained {
            name: "brain".into(),
            scene_hash: "abc".into(),
            mlp: Mlp::new(&[2, 3, 1], &[Activation::Tanh, Activation::Logistic], 5),
            inputs: MinMax::identity(2),
            targets: MinMax::identity(1),
            loss_history: vec![],
            restart_losses: vec![],
            kept_start: 0,
            provenance: None,
            policy: Some(ActionDistribution::Gaussian {
                log_std: vec![-0.5],
            }),
        };
        let b = encode(&t);
        let n = u64::from_le_bytes(b[..8].try_into().unwrap()) as usize;
        assert_eq!((8 + n) % 8, 0);
        let h: serde_json::Value = serde_json::from_slice(&b[8..8 + n]).unwrap();
        let data = &b[8 + n..];
        let read = |name: &str| -> Vec<f64> {
            let o = h[name]["data_offsets"].as_array().unwrap();
            let (a, z) = (
                o[0].as_u64().unwrap() as usize,
                o[1].as_u64().unwrap() as usize,
            );
            data[a..z]
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect()
        };
        assert_eq!(h["layers.1.weight"]["shape"], serde_json::json!([3, 2]));
        assert_eq!(read("layers.1.weight"), t.mlp.weights[0]);
        assert_eq!(read("layers.2.bias"), t.mlp.biases[1]);
        assert_eq!(read("policy.log_std"), vec![-0.5]);
        assert_eq!(h["__metadata__"]["sizes"], "2,3,1");
        assert_eq!(h["__metadata__"]["activations"], "tanh,logistic");
        // Every byte of the data belongs to exactly one tensor.
        let total: u64 = h
            .as_object()
            .unwrap()
            .iter()
            .filter(|(k, _)| *k != "__metadata__")
            .map(|(_, v)| {
                let o = v["data_offsets"].as_array().unwrap();
                o[1].as_u64().unwrap() - o[0].as_u64().unwrap()
            })
            .sum();
        assert_eq!(total as usize, data.len());
    }
}
