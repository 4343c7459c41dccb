//! The typed parameter slots agree with the parameters' serde form (the names a scene
//! writes), and the uncertainty options name real slots.

use fathom_model::vehicles::KindVisitor;
use fathom_model::{BuiltIn, Parameters, Slot, VehicleKind};

/// The scalar keys of a parameter struct's TOML form, in byte order.
fn scalar_keys<P: serde::Serialize>(p: &P) -> Vec<String> {
    let value = toml::Value::try_from(p).expect("parameters serialise");
    let table = value.as_table().expect("a table");
    table
        .iter()
        .filter(|(_, v)| v.is_float() || v.is_integer())
        .map(|(k, _)| k.clone())
        .collect()
}

struct Check;
impl KindVisitor for Check {
    type Output = ();
    fn visit<V: BuiltIn>(self) {
        let mut p = V::base_params(None);
        let slot_names: Vec<&str> = p.slots().iter().map(|(n, _)| *n).collect();
        assert_eq!(
            p.names(),
            slot_names,
            "{}: names() are the slots' names",
            V::NAME
        );
        let mut names: Vec<String> = p.names().iter().map(|n| (*n).to_owned()).collect();
        names.sort();
        let mut keys = scalar_keys(&p);
        keys.sort();
        assert_eq!(names, keys, "{}: slots and serde keys differ", V::NAME);
        for n in V::MASS_PARAMETERS.iter().chain(V::INERTIA_PARAMETERS) {
            assert!(
                matches!(p.slot(n), Some(Slot::Real(_))),
                "{}: uncertainty option names `{n}`, which is not a real parameter",
                V::NAME
            );
        }
        // A write through a slot is a write to the field the scene names.
        let first = names
            .iter()
            .find(|n| matches!(p.slot(n), Some(Slot::Real(_))));
        if let Some(name) = first {
            if let Some(Slot::Real(x)) = p.slot(name) {
                *x = 123.25;
            }
            let value = toml::Value::try_from(&p).expect("parameters serialise");
            assert_eq!(
                value[name.as_str()].as_float().map(f64::to_bits),
                Some(123.25f64.to_bits())
            );
        }
    }
}

#[test]
fn every_vehicles_slots_are_its_scene_parameters() {
    for kind in VehicleKind::ALL {
        if *kind == VehicleKind::File {
            continue; // needs a file: its slots are checked below
        }
        kind.visit(Check);
    }
}

#[test]
fn a_vehicle_files_slots_are_its_density_and_gravity() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vehicles/bluerov2_heavy.toml"
    ))
    .expect("the shipped vehicle file");
    let mut file: fathom_model::vehicles::file::VehicleFile =
        toml::from_str(&text).expect("it parses");
    assert_eq!(file.names(), ["rho", "g"]);
    if let Some(Slot::Real(rho)) = file.slot("rho") {
        *rho = 1000.0;
    }
    assert_eq!(file.rho.to_bits(), 1000f64.to_bits());
}
