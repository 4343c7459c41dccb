//! `fathom check-vehicle`: what the hull's geometry says about the model's buoyancy and
//! inertia.

use clap::Args;
use fathom_model::vehicles::VehicleVisitor;
use fathom_model::{AnyVehicle, BuiltIn, MassProperties};
use fathom_sim::hull::{BUOYANCY_MARGIN, Hull, HullCheck, INERTIA_MARGIN};

use crate::failure::Failure;
use crate::vehicle::VehicleKind;

/// Compare the hull's volume and inertia with the model's buoyancy and inertia.
///
/// The hull is the parry shape used for contacts (docs/WORLD.md): a Myring body of
/// revolution (AUVs) or two pontoons (the Otter). rho g V of what is below the waterline
/// (all of it, submerged) against the buoyancy, the inertia of the hull as a uniform solid
/// of the model's mass against the model's. Prints a warning for each that differs by more
/// than its margin (buoyancy 10 %, inertia 30 %); exit code 0 either way.
#[derive(Debug, Args)]
#[command(
    after_help = "Examples:\n  fathom check-vehicle --vehicle remus100\n  fathom check-vehicle --vehicle nps-auv2 --json"
)]
pub struct CheckVehicleArgs {
    /// The vehicle model.
    #[arg(long, value_parser = crate::vehicle::parser())]
    vehicle: VehicleKind,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

/// Run `fathom check-vehicle`.
pub fn run(args: &CheckVehicleArgs) -> Result<(), Failure> {
    struct Outline;
    impl VehicleVisitor for Outline {
        type Output = (Hull, MassProperties);
        fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
            (v.hull(), v.mass_properties())
        }
    }
    let (hull, mass) = AnyVehicle::default_of(args.vehicle).visit(Outline);
    let check = HullCheck::of(&hull, &mass);
    let warnings = check.warnings();
    if args.json {
        let value = serde_json::json!({
            "hull": hull_json(&hull),
            "waterline": mass.waterline,
            "check": check,
            "margins": { "buoyancy": BUOYANCY_MARGIN, "inertia": INERTIA_MARGIN },
            "warnings": warnings,
        });
        outln!(
            "{}",
            serde_json::to_string_pretty(&value).map_err(|e| Failure::run(anyhow::anyhow!(e)))?
        )?;
        return Ok(());
    }
    outln!("hull: {}", hull_text(&hull))?;
    match mass.waterline {
        Some(z) => outln!(
            "displaced volume     V      = {:.5} m^3 (below the waterline at rest, body z = {z:.4} m)",
            check.volume
        )?,
        None => outln!("displaced volume     V      = {:.5} m^3", check.volume)?,
    }
    outln!(
        "buoyancy             rho g V = {:10.1} N    model B = {:10.1} N    ({:+.1} %)",
        check.geometric_buoyancy,
        check.model_buoyancy,
        100.0 * (check.geometric_buoyancy / check.model_buoyancy - 1.0)
    )?;
    for (k, axis) in ["I_x", "I_y", "I_z"].iter().enumerate() {
        outln!(
            "inertia (uniform, m = {:.1} kg) {axis} = {:10.2} kg m^2    model {:10.2} kg m^2    ({:+.1} %)",
            check.model_mass,
            check.geometric_inertia[k],
            check.model_inertia[k],
            100.0 * (check.geometric_inertia[k] / check.model_inertia[k] - 1.0)
        )?;
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    if warnings.is_empty() {
        outln!(
            "ok: within the margins (buoyancy {:.0} %, inertia {:.0} %)",
            100.0 * BUOYANCY_MARGIN,
            100.0 * INERTIA_MARGIN
        )?;
    }
    Ok(())
}

fn hull_json(hull: &Hull) -> serde_json::Value {
    match hull {
        Hull::Revolution(p) => serde_json::json!({
            "kind": "revolution",
            "length": p.length(), "diameter": p.d,
            "nose": p.a, "middle": p.b, "tail": p.c,
            "nose_exponent": p.n, "tail_angle_rad": p.tail_angle,
        }),
        Hull::Box(b) => serde_json::json!({
            "kind": "box", "length": b.length, "width": b.width, "height": b.height,
        }),
        Hull::Catamaran(p) => serde_json::json!({
            "kind": "catamaran",
            "length": p.length, "pontoon_beam": p.beam, "draft": p.draft,
            "freeboard": p.freeboard, "pontoon_y": p.y_offset, "cw": p.cw, "cb": p.cb,
        }),
    }
}

fn hull_text(hull: &Hull) -> String {
    match hull {
        Hull::Revolution(p) => format!(
            "Myring body of revolution, {:.3} m long, {:.3} m across (nose {:.3} m, middle {:.3} m, tail {:.3} m), convex hull of 48 x 32 points",
            p.length(),
            p.d,
            p.a,
            p.b,
            p.c
        ),
        Hull::Box(b) => format!(
            "a box {:.3} m long, {:.3} m wide, {:.3} m high (an open frame: its volume is not the displacement)",
            b.length, b.width, b.height
        ),
        Hull::Catamaran(p) => format!(
            "two pontoons (a parry compound of two convex parts), {:.3} m long, {:.3} m beam each, centre lines {:.3} m either side, draft {:.4} m at no payload, deck {:.3} m above the CO, C_w = {}, C_b = {}",
            p.length, p.beam, p.y_offset, p.draft, p.freeboard, p.cw, p.cb
        ),
    }
}
