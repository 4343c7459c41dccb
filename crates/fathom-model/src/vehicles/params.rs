//! A vehicle's parameters as typed slots: what a scene's `[vehicle.params]` overrides and
//! what the uncertainty scales, reached through the parameter struct itself (no serde round
//! trip, no second list of the fields).

/// One scalar parameter, borrowed for reading or changing.
#[derive(Debug)]
pub enum Slot<'a> {
    /// A real number in the parameter's own unit.
    Real(&'a mut f64),
    /// A whole number (a count of strips, ...).
    Count(&'a mut usize),
}

/// A parameter struct whose scalar fields can be reached by their scene names.
pub trait Parameters {
    /// Every scalar parameter with its scene name, in declaration order.
    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)>;

    /// The slot named `name`, if there is one.
    fn slot(&mut self, name: &str) -> Option<Slot<'_>> {
        self.slots()
            .into_iter()
            .find_map(|(n, s)| (n == name).then_some(s))
    }

    /// The names of every scalar parameter, in declaration order (those of
    /// [`Parameters::slots`]).
    fn names(&self) -> Vec<&'static str>;
}

/// The slot of one field, chosen by the field's type.
pub trait IntoSlot {
    /// This field as a slot.
    fn slot(&mut self) -> Slot<'_>;
}

impl IntoSlot for f64 {
    fn slot(&mut self) -> Slot<'_> {
        Slot::Real(self)
    }
}

impl IntoSlot for usize {
    fn slot(&mut self) -> Slot<'_> {
        Slot::Count(self)
    }
}

/// Define a parameter struct and its [`Parameters`] impl from one field list, so the slots
/// cannot drift from the fields. Every field must be `f64` or `usize`.
macro_rules! parameters {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $ty ),*
        }

        impl $crate::vehicles::params::Parameters for $name {
            fn slots(&mut self) -> Vec<(&'static str, $crate::vehicles::params::Slot<'_>)> {
                vec![$(
                    (stringify!($field), $crate::vehicles::params::IntoSlot::slot(&mut self.$field))
                ),*]
            }

            fn names(&self) -> Vec<&'static str> {
                vec![$(stringify!($field)),*]
            }
        }
    };
}
pub(crate) use parameters;
