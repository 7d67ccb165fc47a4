//! Sensors and networks: what is recorded, and the layers that read it.

use crate::diagnostics::{Code, Diagnostic};
use crate::syntax::ast::Ident;
use crate::syntax::Span;

// ---------------------------------------------------------------------
// Sensors.
// ---------------------------------------------------------------------

/// `component z` of a vector quantity in a 2-D scene.
pub(in crate::model) fn no_z_component(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "a 2-D scene has no z component").label("z in 2-D")
}

/// `component` given for a sensor of a scalar quantity.
pub(in crate::model) fn scalar_has_no_components(span: Span) -> Diagnostic {
    Diagnostic::new(Code::ValueKind, span, "a scalar quantity has no components")
        .label("not a vector quantity")
}

/// A sensor (`sensor`) records a per-particle property `prop` that some of
/// the particles it reads, of type `ty`, do not carry.
pub(in crate::model) fn sensor_property_not_carried(
    span: Span,
    sensor: &str,
    prop: &str,
    ty: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("sensor `{sensor}` reads `{prop}`, which type `{ty}` does not carry"),
    )
    .label("some particles lack the property")
    .help(format!(
        "declare `{prop} = …` in type `{ty}`, or read only particles that carry it"
    ))
}

/// A sensor key (`of`, `from`, `to`, `interactions`, `thickness`,
/// `reduce`) that the quantity `quantity` does not read; `help` says what
/// it reads instead.
pub(in crate::model) fn sensor_key_not_for(
    span: Span,
    key: &str,
    quantity: &str,
    help: String,
) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyConflict,
        span,
        format!("`{key}` does not apply to `record {quantity}`"),
    )
    .label("not read by this quantity")
    .help(help)
}

/// An entry of `interactions` that is not a path naming interactions.
pub(in crate::model) fn not_an_interaction_name(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "`interactions` takes the names of interactions",
    )
    .label("not a name")
    .help("name them as a `switch` does: `interactions springs, cells[*].lj`")
}

/// `interactions` names `name`, which has no potential energy (`why`).
pub(in crate::model) fn no_potential_energy(span: Span, name: &str, why: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{name}` has no potential energy to record"),
    )
    .label("no potential energy")
    .help(format!(
        "{why}; name the pair, bond, angle, dihedral and tether interactions"
    ))
}

/// A sensor of `quantity`, an energy of every interaction, in a scene with
/// `kernel`, whose energy is not computed (so the total would lack it).
pub(in crate::model) fn sensor_energy_not_computed(
    span: Span,
    quantity: &str,
    kernel: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{quantity}` of every interaction would leave out `{kernel}`"),
    )
    .label("its energy is not computed")
    .help(
        "the energy of the particle methods (`pair sph`, `pair dem`) is not computed; record `potential_energy` naming the other interactions in `interactions`, and `kinetic_energy` with `reduce sum`",
    )
}

/// A `potential_energy` of every interaction in a scene with none that
/// has one.
pub(in crate::model) fn no_interaction_with_energy(span: Span, quantity: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("no interaction of this scene has a `{quantity}`"),
    )
    .label("nothing to record")
    .help("pair, bond, angle, dihedral and tether interactions have a potential energy")
}

/// A quantity that reads velocities as thermal motion, under the
/// overdamped integrator.
pub(in crate::model) fn sensor_needs_inertia(span: Span, quantity: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{quantity}` needs the velocities of inertial motion"),
    )
    .label("the overdamped integrator has none")
    .help("under `integrator overdamped` a velocity is F/γ plus noise, not thermal motion; record it under `integrator verlet` (a Langevin bath's temperature is its `temperature`)")
}

/// A quantity of the box in a box open along `axis`.
pub(in crate::model) fn sensor_needs_bounded_box(
    span: Span,
    quantity: &str,
    axis: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{quantity}` needs the box's volume, and the box is open along {axis}"),
    )
    .label("no volume")
    .help(format!(
        "bound {axis} in the scene, `{axis} lo .. hi, periodic` or `, reflect`: particles free to leave along an axis have no volume"
    ))
}

/// A `pressure` in a scene with `what` (a rigid bond, a particle method),
/// whose virial is not computed (`why`).
pub(in crate::model) fn sensor_virial_not_computed(
    span: Span,
    quantity: &str,
    what: &str,
    why: &str,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{quantity}` cannot be recorded in a scene with `{what}`"),
    )
    .label("its virial is missing")
    .help(format!(
        "{why}, and a pressure without it would be wrong; only the virial of central pair kernels, bonds, angles and dihedrals is computed"
    ))
}

/// A sensor `sensor` of `quantity` whose selection has no degree of
/// freedom (every particle frozen, massless, or held by rigid bonds).
pub(in crate::model) fn sensor_no_freedom(span: Span, sensor: &str, quantity: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("sensor `{sensor}` reads `{quantity}` of particles with no degree of freedom"),
    )
    .label("nothing moves")
    .help("its selection is frozen, massless or held entirely by rigid bonds; select particles that move")
}

/// A property `key` that names a sensor (`from`, `of`) given something
/// other than a name.
pub(in crate::model) fn not_a_sensor_name(span: Span, key: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        format!("`{key}` takes a sensor name"),
    )
    .label("not a name")
}

// ---------------------------------------------------------------------
// Networks and their layers.
// ---------------------------------------------------------------------

/// A network (`name`) with no `layer` block.
pub(in crate::model) fn network_without_layers(name: &Ident) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        name.span,
        format!("network `{}` has no layers", name.name),
    )
    .label("no layers")
    .help("add `layer input { size 165; from SENSOR }` and further layers")
}

/// The first layer of a network, with no `from`.
pub(in crate::model) fn input_without_sensor(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        span,
        "the first layer of a network reads a sensor",
    )
    .label("no `from`")
    .help("add `from SENSOR` to the input layer")
}

/// `from` in a layer other than the first.
pub(in crate::model) fn sensor_not_input(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyUnknown,
        span,
        "only the first layer reads a sensor",
    )
    .label("not the input layer")
    .help("move `from` to the first layer")
}

/// An input layer reading a `sensor` with no `frames`, whose size is
/// therefore unknown.
pub(in crate::model) fn sensor_without_frames(span: Span, sensor: &str) -> Diagnostic {
    Diagnostic::new(
        Code::ShapeMismatch,
        span,
        format!("sensor `{sensor}` records without a frame count, so its size is unknown"),
    )
    .label("unbounded input")
    .help("give the sensor `frames N`")
}

/// An input layer (`layer`) of `size` neurons reading a `sensor` that
/// gives `values` = `channels` × `frames`.
pub(in crate::model) fn input_size_mismatch(
    span: Span,
    layer: &str,
    size: usize,
    sensor: &str,
    values: usize,
    channels: usize,
    frames: u64,
) -> Diagnostic {
    Diagnostic::new(
        Code::ShapeMismatch,
        span,
        format!(
            "layer `{layer}` has {size} neurons, but sensor `{sensor}` gives {values} values ({channels} channels × {frames} frames)"
        ),
    )
    .label("sizes differ")
    .help(format!(
        "set `size {values}`, or change the sensor's channels or frames"
    ))
}

/// A layer (`layer`) after the first with no `size`.
pub(in crate::model) fn layer_without_size(span: Span, layer: &str) -> Diagnostic {
    Diagnostic::new(
        Code::PropertyMissing,
        span,
        format!("layer `{layer}` needs a `size`"),
    )
    .label("how many neurons?")
    .help("add `size 3`")
}

// ---------------------------------------------------------------------
// Neurons read by a switch.
// ---------------------------------------------------------------------

/// A switch condition that does not name a neuron (`network.layer` or
/// `network.layer[i]`).
pub(in crate::model) fn not_a_neuron(span: Span) -> Diagnostic {
    Diagnostic::new(
        Code::ValueKind,
        span,
        "a switch condition reads a neuron: `network.layer` or `network.layer[i]`",
    )
    .label("not a neuron")
    .help("write e.g. `when classifier.output < 0.5`")
}

/// A `layer` that the network `net` does not have; `help` is a
/// did-you-mean or the list of its layers.
pub(in crate::model) fn no_such_layer(
    span: Span,
    net: &str,
    layer: &str,
    help: String,
) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("network `{net}` has no layer `{layer}`"),
    )
    .label("no such layer")
    .help(help)
}

/// A neuron index `k` into a `layer` of `size` neurons.
pub(in crate::model) fn neuron_out_of_range(
    span: Span,
    layer: &str,
    size: usize,
    k: i64,
) -> Diagnostic {
    Diagnostic::new(
        Code::ValueRange,
        span,
        format!("layer `{layer}` has {size} neurons; index {k} is out of range"),
    )
    .label("out of range")
}

/// A `layer` of `size` > 1 neurons of network `net`, read with no index.
pub(in crate::model) fn which_neuron(
    span: Span,
    net: &str,
    layer: &str,
    size: usize,
) -> Diagnostic {
    Diagnostic::new(
        Code::SelectorNotOne,
        span,
        format!("layer `{layer}` has {size} neurons; say which"),
    )
    .label("which neuron?")
    .help(format!("write `{net}.{layer}[0]`"))
}

/// An input layer of `size` neurons reading several sensors (or windows)
/// that give `values` in all; `parts` lists each sensor's channels and
/// frames.
pub(in crate::model) fn inputs_size_mismatch(
    span: Span,
    layer: &str,
    size: usize,
    values: usize,
    parts: &[(String, usize, u64)],
) -> Diagnostic {
    let list: Vec<String> = parts
        .iter()
        .map(|(s, c, f)| format!("`{s}` {c} channels × {f} frames"))
        .collect();
    Diagnostic::new(
        Code::ShapeMismatch,
        span,
        format!(
            "layer `{layer}` has {size} neurons, but its sensors give {values} values ({})",
            list.join(" + ")
        ),
    )
    .label("sizes differ")
    .help(format!(
        "set `size {values}`, or change the sensors' channels, frames or the `window`"
    ))
}

/// A `window` on a layer that is not the input of a network firing `every`
/// interval (`input` false: not the input layer at all).
pub(in crate::model) fn window_without_every(span: Span, input: bool) -> Diagnostic {
    let (msg, help) = if input {
        (
            "`window` is for a network that fires `every` interval",
            "add `every 10 ms` to the network, or remove `window`: a network that fires once reads every frame of its sensors",
        )
    } else {
        (
            "`window` belongs to the input layer",
            "move it to the first layer, the one with `from`",
        )
    };
    Diagnostic::new(Code::PropertyConflict, span, msg)
        .label("no effect here")
        .help(help)
}

/// `recurrent` on the input or output layer (`edge`), or on a network that
/// fires once.
pub(in crate::model) fn recurrent_misplaced(span: Span, edge: bool) -> Diagnostic {
    let (msg, help) = if edge {
        (
            "`recurrent` is for a hidden layer",
            "the input layer reads the sensors and the output layer drives the physics: put the memory in a layer between them",
        )
    } else {
        (
            "`recurrent` is for a network that fires `every` interval",
            "a recurrent layer remembers its last fire: add `every 10 ms` to the network, or remove `recurrent`",
        )
    };
    Diagnostic::new(Code::PropertyConflict, span, msg)
        .label("no memory here")
        .help(help)
}

/// `each` naming something other than component instances.
pub(in crate::model) fn each_not_instances(span: Span, text: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NameUnknown,
        span,
        format!("`each {text}` names no component instance"),
    )
    .label("no agents here")
    .help("`each` names the instances a component was placed as (`place bot() as bots[i]`, then `each bots`); an agent of one particle is a component of one particle")
}
