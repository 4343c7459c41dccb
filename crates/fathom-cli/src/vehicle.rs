//! `--vehicle NAME`: any vehicle of the registry, its names and descriptions from there.

pub use fathom_model::VehicleKind;

/// The clap parser of a vehicle name: the registry's names are the possible values, each
/// with its description in `--help`.
pub fn parser() -> impl clap::builder::TypedValueParser<Value = VehicleKind> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        VehicleKind::ALL
            .iter()
            .map(|k| PossibleValue::new(k.name()).help(k.description())),
    )
    .map(|name| VehicleKind::from_name(&name).expect("clap only passes listed names"))
}
