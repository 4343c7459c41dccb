//! What every built-in vehicle tells the other layers, and the registry macro that lists
//! them once.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::Actuated;
use crate::ModelError;
use crate::hull::Hull;
use crate::linearize::LinearModel;

/// Which physics a vehicle is built with: MSS as it is (the default, so results agree with
/// the reference to round-off), every correction of `docs/MODEL.md`, or the named ones.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Physics {
    /// Reproduce MSS, oddities included.
    #[default]
    Mss,
    /// Every correction on.
    Corrected,
    /// Only the named corrections (names as in the vehicle's
    /// [`BuiltIn::CORRECTIONS`]).
    Only(Vec<String>),
}

impl Physics {
    /// Whether correction `name` is on. Errors on a name the vehicle does not have.
    pub fn wants<V: BuiltIn>(&self, name: &'static str) -> bool {
        debug_assert!(V::CORRECTIONS.contains(&name), "{name} is not listed");
        match self {
            Physics::Mss => false,
            Physics::Corrected => true,
            Physics::Only(names) => names.iter().any(|n| n == name),
        }
    }

    /// Refuse a correction name that `V` does not have.
    pub fn check<V: BuiltIn>(&self) -> Result<(), ModelError> {
        if let Physics::Only(names) = self
            && let Some(bad) = names.iter().find(|n| !V::CORRECTIONS.contains(&n.as_str()))
        {
            return Err(ModelError::UnknownCorrection {
                vehicle: V::NAME,
                name: bad.clone(),
                known: V::CORRECTIONS.join(", "),
            });
        }
        Ok(())
    }
}

/// Mass, buoyancy and inertia of a vehicle, for checks against its hull's geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassProperties {
    /// Water density used for the buoyancy (kg/m^3).
    pub rho: f64,
    /// Acceleration of gravity (m/s^2).
    pub g: f64,
    /// Mass m (kg).
    pub mass: f64,
    /// Buoyancy B (N).
    pub buoyancy: f64,
    /// Principal moments of inertia, `[I_x I_y I_z]` (kg m^2).
    pub inertia: [f64; 3],
    /// For a floating vehicle, the body z of the free surface at rest (m, z down); none
    /// for a submerged one (its whole hull displaces water).
    pub waterline: Option<f64>,
}

/// The seed paper's linear models of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperModels {
    /// Steering `[v r psi]`, seed eq. 14.
    pub steering: LinearModel,
    /// Diving `[q theta z]`, seed eq. 19.
    pub diving: LinearModel,
    /// Diving with the heave velocity kept, `[w q theta z]`.
    pub diving_with_heave: LinearModel,
}

/// A vehicle of the registry: how it is built from parameters and which physics, and what
/// the other layers need to know of it.
pub trait BuiltIn: Actuated + Clone + std::fmt::Debug + Into<super::AnyVehicle> + 'static {
    /// Its parameters (serde, so a scene's `[vehicle.params]` can override any by name).
    type Params: Serialize
        + DeserializeOwned
        + Default
        + Clone
        + std::fmt::Debug
        + super::Parameters;
    /// One line on the vehicle and its source, for `--help` texts.
    const DESCRIPTION: &'static str;
    /// The names of its corrections of MSS behaviour.
    const CORRECTIONS: &'static [&'static str];
    /// The parameters the `mass` uncertainty option scales.
    const MASS_PARAMETERS: &'static [&'static str];
    /// The parameters the `inertia` uncertainty option scales; empty when the inertia
    /// follows from the mass.
    const INERTIA_PARAMETERS: &'static [&'static str];
    /// Names of the actuators as they act on the vehicle, with the unit in the name where
    /// it is not SI (`delta_r`, `n_rpm`): the columns recorders write.
    const ACTUATOR_NAMES: &'static [&'static str];

    /// Parameters that `fathom eval` also reads per row, from columns of these names (the
    /// arguments of the MSS function beyond the state, the commands and the current).
    const ROW_PARAMETERS: &'static [&'static str] = &[];
    /// The `fathom eval` columns of the current: speed (m/s), direction (rad), vertical
    /// speed (m/s), as the MSS reference files name them.
    const CURRENT_COLUMNS: [&'static str; 3] = ["Vc", "betaVc", "w_c"];

    /// The parameters a scene starts from before its `[vehicle.params]` overrides: the
    /// defaults, or (a file vehicle) the scene's vehicle file.
    fn base_params(definition: Option<&super::file::VehicleFile>) -> Self::Params {
        let _ = definition;
        Self::Params::default()
    }

    /// Set row parameter `index` (into [`Self::ROW_PARAMETERS`]) to `value`.
    fn set_row_parameter(params: &mut Self::Params, index: usize, value: f64) {
        let _ = (params, index, value);
    }

    /// The commands that give the body wrench `tau` through the vehicle's thrust
    /// allocation (within the actuators' limits), and the part of `tau` they cannot give
    /// (N, N m; body axes); none for a vehicle without an allocation.
    fn allocate_wrench(
        &self,
        tau: &nalgebra::Vector6<f64>,
    ) -> Option<(Self::Command, nalgebra::Vector6<f64>)> {
        let _ = tau;
        None
    }

    /// The actuators' values (rad, rpm, ...) at state `x` under command `u`, into
    /// `out[..ACTUATOR_NAMES.len()]`.
    fn actuators(&self, x: &Self::State, u: &Self::Command, out: &mut [f64]);

    /// The vehicle with these parameters and physics.
    fn build(params: Self::Params, physics: &Physics) -> Result<Self, ModelError>;
    /// Its parameters.
    fn params(&self) -> &Self::Params;
    /// The hull (for contacts and drawing).
    fn hull(&self) -> Hull;
    /// Mass, buoyancy and inertia.
    fn mass_properties(&self) -> MassProperties;
    /// The seed paper's models from the coefficients (eq. 14, 19) at `speed` (m/s) and
    /// propeller `n_rpm`, where the vehicle has them.
    fn paper_models(&self, speed: f64, n_rpm: f64) -> Option<PaperModels> {
        let _ = (speed, n_rpm);
        None
    }
}

/// The most actuators a vehicle may have (the fixed size of a sample's actuator array).
pub const MAX_ACTUATORS: usize = 16;

/// Generic code over every built-in vehicle, given one.
pub trait VehicleVisitor {
    /// What the visit gives.
    type Output;
    /// Visit the vehicle `v`.
    fn visit<V: BuiltIn>(self, v: &V) -> Self::Output;
}

/// Generic code over every built-in vehicle type (before one is built).
pub trait KindVisitor {
    /// What the visit gives.
    type Output;
    /// Visit the type `V`.
    fn visit<V: BuiltIn>(self) -> Self::Output;
}

/// Lists the built-in vehicles once: `Variant => path::Type`. Generates [`VehicleKind`],
/// [`AnyVehicle`] and the dispatch to [`VehicleVisitor`] and [`KindVisitor`].
///
/// [`VehicleKind`]: super::VehicleKind
/// [`AnyVehicle`]: super::AnyVehicle
macro_rules! registry {
    ($($variant:ident => $ty:ty),+ $(,)?) => {
        /// A built-in vehicle, by kind (its name in scenes and on the command line).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum VehicleKind {
            $(
                #[doc = concat!("`", stringify!($ty), "`")]
                $variant
            ),+
        }

        /// A built vehicle of any kind.
        #[derive(Debug, Clone)]
        #[allow(
            clippy::large_enum_variant,
            reason = "built once per run and only visited by reference"
        )]
        pub enum AnyVehicle {
            $(
                #[doc = concat!("`", stringify!($ty), "`")]
                $variant($ty)
            ),+
        }

        impl VehicleKind {
            /// Every kind, in registry order.
            pub const ALL: &'static [VehicleKind] = &[$(VehicleKind::$variant),+];
            /// Every kind's name, in registry order.
            pub const NAMES: &'static [&'static str] =
                &[$(<$ty as $crate::Vehicle>::NAME),+];

            /// The name (`nps-auv2`, ...).
            pub fn name(self) -> &'static str {
                match self { $(VehicleKind::$variant => <$ty as $crate::Vehicle>::NAME),+ }
            }
            /// One line on the vehicle.
            pub fn description(self) -> &'static str {
                match self { $(VehicleKind::$variant => <$ty as BuiltIn>::DESCRIPTION),+ }
            }
            /// The kind of this name.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|k| k.name() == name)
            }
            /// Generic code over the kind's type.
            pub fn visit<R: KindVisitor>(self, r: R) -> R::Output {
                match self { $(VehicleKind::$variant => r.visit::<$ty>()),+ }
            }
        }

        impl AnyVehicle {
            /// Its kind.
            pub fn kind(&self) -> VehicleKind {
                match self { $(AnyVehicle::$variant(_) => VehicleKind::$variant),+ }
            }
            /// Generic code over the vehicle.
            pub fn visit<R: VehicleVisitor>(&self, r: R) -> R::Output {
                match self { $(AnyVehicle::$variant(v) => r.visit(v)),+ }
            }
        }

        $(
            impl From<$ty> for AnyVehicle {
                fn from(v: $ty) -> Self {
                    AnyVehicle::$variant(v)
                }
            }
        )+
    };
}

pub(crate) use registry;

impl std::fmt::Display for super::VehicleKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for super::VehicleKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Self::from_name(&name).ok_or_else(|| serde::de::Error::unknown_variant(&name, Self::NAMES))
    }
}

impl Serialize for super::VehicleKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl super::AnyVehicle {
    /// The vehicle's name.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
    /// Names of its actuators ([`BuiltIn::ACTUATOR_NAMES`]).
    pub fn actuator_names(&self) -> &'static [&'static str] {
        struct Names;
        impl VehicleVisitor for Names {
            type Output = &'static [&'static str];
            fn visit<V: BuiltIn>(self, _v: &V) -> Self::Output {
                V::ACTUATOR_NAMES
            }
        }
        self.visit(Names)
    }
    /// The name of each plane's input ([`crate::Actuated::INPUT_NAMES`]); the
    /// plane's fin name where the vehicle has no input for it.
    pub fn input_names(&self) -> crate::PerPlane<&'static str> {
        struct Inputs;
        impl VehicleVisitor for Inputs {
            type Output = crate::PerPlane<&'static str>;
            fn visit<V: BuiltIn>(self, _v: &V) -> Self::Output {
                let name = |plane: crate::Plane| {
                    V::input_of(plane).map_or(plane.fin_name(), |i| V::INPUT_NAMES[i])
                };
                crate::PerPlane {
                    steering: name(crate::Plane::Steering),
                    diving: name(crate::Plane::Diving),
                }
            }
        }
        self.visit(Inputs)
    }
    /// Its mass, buoyancy and inertia ([`BuiltIn::mass_properties`]).
    pub fn mass_properties(&self) -> MassProperties {
        struct Props;
        impl VehicleVisitor for Props {
            type Output = MassProperties;
            fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
                v.mass_properties()
            }
        }
        self.visit(Props)
    }
    /// The unit of its plane inputs ([`crate::Actuated::INPUT_UNIT`]).
    pub fn input_unit(&self) -> &'static str {
        struct Unit;
        impl VehicleVisitor for Unit {
            type Output = &'static str;
            fn visit<V: BuiltIn>(self, _v: &V) -> Self::Output {
                V::INPUT_UNIT
            }
        }
        self.visit(Unit)
    }
    /// The default vehicle of a kind (MSS physics, published parameters).
    pub fn default_of(kind: super::VehicleKind) -> Self {
        struct Default;
        impl KindVisitor for Default {
            type Output = super::AnyVehicle;
            fn visit<V: BuiltIn>(self) -> super::AnyVehicle {
                match V::build(V::Params::default(), &Physics::Mss) {
                    Ok(v) => v.into(),
                    Err(e) => unreachable!("the published parameters build: {e}"),
                }
            }
        }
        kind.visit(Default)
    }
}
