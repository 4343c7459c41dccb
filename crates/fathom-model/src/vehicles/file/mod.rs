//! A vehicle defined in a file: the standard marine-craft form
//! `M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau` (\[Fossen2021\] Ch. 6-7) from
//! the numbers of a [`VehicleFile`], with thrusters through an allocation matrix derived
//! from their geometry.
//!
//! - `M = M_RB + M_A`: `M_RB` from the mass, the inertia dyadic about the CG and the CG
//!   (\[Fossen2021\] Eq. 3.44 via `H(r_g)`), `M_A` diagonal from the SNAME derivatives or
//!   given whole; `M` must be symmetric positive definite.
//! - `C = C_RB(nu_2) + C_A(nu_r)`: `C_RB` in the linear-velocity-independent form
//!   (\[Fossen2021\] Eq. 3.63, so that the current enters through `nu_r`, Property 8.1),
//!   `C_A = m2c(M_A, nu_r)` (Thm. 3.2).
//! - damping `D_l nu_r + D_q (|nu_r| nu_r)` (SNAME signs: every diagonal derivative <= 0,
//!   a full matrix negative semi-definite).
//! - restoring from W = m g, B, the CG and CB (\[Fossen2021\] Eq. 4.6).
//! - `tau = K T(a)`: column i of the allocation matrix `K` is `[d_i; r_i x d_i]` for a
//!   thruster at `r_i` pushing along `d_i` (\[Fossen2021\] Sec. 11.2.1); `a` the thruster
//!   states, each a first-order lag of its command within its limits; `T` the thrust curve.

mod builtin;
mod spec;

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, SVector, Vector3, Vector6};

pub use builtin::BLUEROV2_HEAVY;
pub use spec::{
    AddedMassSpec, BoxSpec, DampingSpec, FinSpec, Inertia, LinearDamping, QuadraticDamping,
    RigidBodySpec, ThrustCurve, ThrusterSpec, VehicleFile,
};

use crate::actuator::satlim;
use crate::coriolis::m2c;
use crate::current::CurrentFrame;
use crate::kinematics::{EulerTrig, eta_dot_trig};
use crate::restoring::g_eta_trig;
use crate::rigid_body::{c_rb_from_cg, m_rb_from_cg};
use crate::vehicle::check_finite;
use crate::{Current, ModelError, Nu, Vehicle};

/// The most actuators (thrusters and fins together) a vehicle file may have.
pub const MAX_THRUSTERS: usize = 12;

/// The state `[u v w p q r x y z phi theta psi a_1 .. a_12]`: the rigid body, then each
/// thruster's state (its command after the lag; unused slots stay 0).
pub type FileState = SVector<f64, 24>;
/// The thruster commands `[c_1 .. c_12]` (each in its thruster's command unit).
pub type FileCommand = SVector<f64, MAX_THRUSTERS>;

/// A thrust curve as built: quadratic, or a table interpolated linearly.
#[derive(Debug, Clone, PartialEq)]
enum Curve {
    Quadratic { k: f64, k_astern: f64 },
    Table(Vec<[f64; 2]>),
}

impl Curve {
    /// Thrust (N) at command `a`.
    fn thrust(&self, a: f64) -> f64 {
        match self {
            Curve::Quadratic { k, k_astern } => {
                if a >= 0.0 {
                    k * a * a
                } else {
                    -k_astern * a * a
                }
            }
            Curve::Table(t) => interpolate(t, a, 0, 1),
        }
    }
    /// The command that gives thrust `f` (N) (the curve is increasing).
    fn command(&self, f: f64) -> f64 {
        match self {
            Curve::Quadratic { k, k_astern } => {
                if f >= 0.0 {
                    (f / k).sqrt()
                } else {
                    -(-f / k_astern).sqrt()
                }
            }
            Curve::Table(t) => interpolate(t, f, 1, 0),
        }
    }
}

/// Linear interpolation in the increasing column `from` of `t`, clamped at the ends.
fn interpolate(t: &[[f64; 2]], x: f64, from: usize, to: usize) -> f64 {
    if x.is_nan() {
        return f64::NAN; // (the runner stops a run whose state is not finite)
    }
    let first = t[0];
    let last = t[t.len() - 1];
    if x <= first[from] {
        return first[to];
    }
    if x >= last[from] {
        return last[to];
    }
    let hi = t.partition_point(|p| p[from] <= x).clamp(1, t.len() - 1);
    let (p0, p1) = (t[hi - 1], t[hi]);
    p0[to] + (x - p0[from]) / (p1[from] - p0[from]) * (p1[to] - p0[to])
}

/// A thruster as built.
#[derive(Debug, Clone, PartialEq)]
struct Thruster {
    limits: [f64; 2],
    time_constant: f64,
    curve: Curve,
}

/// A control surface as built.
#[derive(Debug, Clone, PartialEq)]
struct Fin {
    position: Vector3<f64>,
    lift: Vector3<f64>,
    /// `1/2 rho A C_L_delta` (N s^2/m^2 per rad).
    gain: f64,
    limit: f64,
    time_constant: f64,
}

/// A vehicle built from a [`VehicleFile`].
#[derive(Debug, Clone)]
pub struct FileVehicle {
    spec: VehicleFile,
    m: Matrix6<f64>,
    m_inv: Matrix6<f64>,
    m_a: Matrix6<f64>,
    r_g: Vector3<f64>,
    r_b: Vector3<f64>,
    i_g: Matrix3<f64>,
    weight: f64,
    buoyancy: f64,
    d_linear: Matrix6<f64>,
    d_quadratic: Quadratic,
    thrusters: Vec<Thruster>,
    /// The fins, whose command slots follow the thrusters'.
    fins: Vec<Fin>,
    /// The allocation matrix K (6 x thrusters) and its weighted pseudo-inverse.
    allocation: DMatrix<f64>,
    allocation_pinv: DMatrix<f64>,
}

/// A wrench through the allocation: the commands, what they deliver within the thrusters'
/// limits, and what they cannot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocated {
    /// The thruster commands (within their limits).
    pub commands: FileCommand,
    /// The wrench the commands give, `K T(u)` (N, N m; body axes).
    pub delivered: Vector6<f64>,
    /// The wrench asked for less the delivered one: what the thrusters' limits, or a
    /// direction `K` does not span, leave out.
    pub unmet: Vector6<f64>,
}

fn file_err(key: impl Into<String>, message: impl Into<String>) -> ModelError {
    ModelError::InvalidFile {
        key: key.into(),
        message: message.into(),
    }
}

/// `Err` naming `key` unless `v` is finite and `> 0`.
fn positive(key: &str, v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(file_err(
            key,
            format!("expected a finite value > 0, got {v}"),
        ))
    }
}

/// The symmetric part of `a` is positive (semi-)definite: its smallest eigenvalue.
fn smallest_eigenvalue(a: &Matrix6<f64>) -> f64 {
    let s = 0.5 * (a + a.transpose());
    s.symmetric_eigenvalues().min()
}

impl FileVehicle {
    /// Build the vehicle; an error names the file's key and what was expected.
    pub fn new(spec: VehicleFile) -> Result<Self, ModelError> {
        if let Some((i, v)) = spec_numbers(&spec).find(|(_, v)| !v.is_finite()) {
            return Err(file_err(i, format!("expected a finite number, got {v}")));
        }
        let rho = positive("rho", spec.rho)?;
        let g = positive("g", spec.g)?;
        let rb = &spec.rigid_body;
        let mass = positive("rigid_body.mass", rb.mass)?;
        let i_g = inertia(&rb.inertia)?;
        let r_g = Vector3::from(rb.cg);
        let r_b = Vector3::from(rb.cb);
        let buoyancy = match (rb.buoyancy, rb.volume) {
            (Some(b), None) => positive("rigid_body.buoyancy", b)?,
            (None, Some(v)) => rho * g * positive("rigid_body.volume", v)?,
            _ => {
                return Err(file_err(
                    "rigid_body",
                    "give exactly one of `buoyancy` (N) and `volume` (m^3)",
                ));
            }
        };
        let m_a = added_mass(&spec.added_mass)?;
        let m = m_rb_from_cg(mass, &r_g, &i_g) + m_a;
        if smallest_eigenvalue(&m) <= 0.0 || (m - m.transpose()).amax() > 1e-9 * m.amax() {
            return Err(file_err(
                "added_mass",
                "M = M_RB + M_A must be symmetric positive definite",
            ));
        }
        let m_inv = m
            .try_inverse()
            .ok_or_else(|| file_err("rigid_body", "the mass matrix is singular"))?;
        let (d_linear, d_quadratic) = damping(&spec.damping)?;
        let (thrusters, allocation) = thrusters(&spec)?;
        let fins = fins(&spec, thrusters.len())?;
        let allocation_pinv = weighted_pinv(&allocation, &spec)?;
        Ok(Self {
            weight: mass * g,
            spec,
            m,
            m_inv,
            m_a,
            r_g,
            r_b,
            i_g,
            buoyancy,
            d_linear,
            d_quadratic,
            thrusters,
            fins,
            allocation,
            allocation_pinv,
        })
    }

    /// The file it was built from.
    pub fn spec(&self) -> &VehicleFile {
        &self.spec
    }
    /// The added-mass matrix M_A.
    pub fn m_a(&self) -> Matrix6<f64> {
        self.m_a
    }
    /// Weight W = m g and buoyancy B (N).
    pub fn weight_buoyancy(&self) -> (f64, f64) {
        (self.weight, self.buoyancy)
    }
    /// The number of thrusters.
    pub fn thruster_count(&self) -> usize {
        self.thrusters.len()
    }
    /// The allocation matrix K (6 x thrusters): `tau = K T`.
    pub fn allocation(&self) -> &DMatrix<f64> {
        &self.allocation
    }

    /// `C(nu, nu_r) = C_RB(nu_2) + C_A(nu_r)`.
    pub fn coriolis(&self, nu_2: &Vector3<f64>, nu_r: &Vector6<f64>) -> Matrix6<f64> {
        c_rb_from_cg(self.spec.rigid_body.mass, &self.r_g, &self.i_g, nu_2) + m2c(&self.m_a, nu_r)
    }

    /// The thrusts (N) that give the body wrench `tau` by the weighted pseudo-inverse of K
    /// (the least-squares solution of least `sum w_i T_i^2`; exact where K has full row
    /// rank, where it is MSS's `allocPseudoinverse`).
    pub fn allocate(&self, tau: &Vector6<f64>) -> DVector<f64> {
        &self.allocation_pinv * DVector::from_column_slice(tau.as_slice())
    }

    /// The commands that give the wrench `tau`, within each thruster's limits (a wrench
    /// beyond them is not reached).
    pub fn commands_for(&self, tau: &Vector6<f64>) -> FileCommand {
        let t = self.allocate(tau);
        let mut u = FileCommand::zeros();
        for (i, th) in self.thrusters.iter().enumerate() {
            let c = th.curve.command(t[i]);
            // (A NaN stays NaN, for xdot to refuse, rather than becoming a limit.)
            u[i] = if c.is_nan() {
                c
            } else {
                satlim(c, th.limits[0], th.limits[1])
            };
        }
        u
    }

    /// The commands for the wrench `tau` ([`FileVehicle::commands_for`]), the wrench they
    /// deliver and the part of `tau` they do not.
    pub fn allocation_for(&self, tau: &Vector6<f64>) -> Allocated {
        let commands = self.commands_for(tau);
        let delivered = self.wrench(commands.as_slice());
        Allocated {
            commands,
            delivered,
            unmet: tau - delivered,
        }
    }

    /// The thrust (N) of thruster `i` at value `a`, within its limits.
    pub fn thrust(&self, i: usize, a: f64) -> f64 {
        let th = &self.thrusters[i];
        th.curve.thrust(satlim(a, th.limits[0], th.limits[1]))
    }

    /// The body wrench of the thruster values `a` (after limits): `K T(a)`.
    pub fn wrench(&self, a: &[f64]) -> Vector6<f64> {
        let mut tau = Vector6::zeros();
        for (i, &value) in a.iter().enumerate().take(self.thrusters.len()) {
            let f = self.thrust(i, value);
            tau += f * Vector6::from_iterator(self.allocation.column(i).iter().copied());
        }
        tau
    }

    /// Each actuator's lag and limits, in slot order (thrusters, then fins).
    fn lags(&self) -> impl Iterator<Item = (f64, [f64; 2])> + '_ {
        let thrusters = self.thrusters.iter().map(|t| (t.time_constant, t.limits));
        thrusters.chain(
            self.fins
                .iter()
                .map(|f| (f.time_constant, [-f.limit, f.limit])),
        )
    }

    /// What acts of each actuator: its state after the lag, or its command without one.
    fn acting(&self, x: &FileState, u: &FileCommand) -> [f64; MAX_THRUSTERS] {
        let mut a = [0.0; MAX_THRUSTERS];
        for (i, (lag, _)) in self.lags().enumerate() {
            a[i] = if lag > 0.0 { x[12 + i] } else { u[i] };
        }
        a
    }

    /// The body wrench of the fins at deflections `a[n_thrusters..]` (rad, saturated) with
    /// the relative surge speed `u_r`: lift `1/2 rho A C_L_delta delta u_r |u_r|` along each
    /// fin's lift direction, and its moment about the CO.
    ///
    /// # Source
    /// The fin lift of MSS `remus100.m` (`0.5 rho U^2 A C_L_delta delta`, Allen et al.
    /// 2000), along a direction the file gives; \[Fossen2021\] Sec. 9.5 (control surfaces).
    pub fn fin_wrench(&self, a: &[f64], u_r: f64) -> Vector6<f64> {
        let mut tau = Vector6::zeros();
        let n = self.thrusters.len();
        for (j, f) in self.fins.iter().enumerate() {
            let delta = crate::actuator::sat(a[n + j], f.limit);
            let force = f.gain * delta * u_r * u_r.abs() * f.lift;
            let moment = f.position.cross(&force);
            tau += Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        }
        tau
    }

    /// The number of actuators (thrusters, then fins: the command slots in use).
    pub fn actuator_count(&self) -> usize {
        self.thrusters.len() + self.fins.len()
    }

    fn damping(&self, nu_r: &Vector6<f64>) -> Vector6<f64> {
        let q = nu_r.abs().component_mul(nu_r);
        self.d_linear * nu_r
            + match &self.d_quadratic {
                Quadratic::Diagonal(d) => d.component_mul(&q),
                Quadratic::Full(m) => **m * q,
            }
    }
}

/// Every number of the file with its key, for the finiteness check.
fn spec_numbers(s: &VehicleFile) -> impl Iterator<Item = (String, f64)> + '_ {
    let rb = &s.rigid_body;
    let mut v: Vec<(String, f64)> = vec![
        ("rho".into(), s.rho),
        ("g".into(), s.g),
        ("rigid_body.mass".into(), rb.mass),
    ];
    for (k, x) in rb.cg.iter().chain(&rb.cb).enumerate() {
        v.push((
            format!("rigid_body.{}", if k < 3 { "cg" } else { "cb" }),
            *x,
        ));
    }
    for (i, t) in s.thrusters.iter().enumerate() {
        for x in t.position.iter().chain(&t.direction).chain(&t.limits) {
            v.push((format!("thruster[{i}]"), *x));
        }
        v.push((format!("thruster[{i}].time_constant"), t.time_constant));
    }
    for (i, f) in s.fins.iter().enumerate() {
        for x in f.position.iter().chain(&f.lift) {
            v.push((format!("fin[{i}]"), *x));
        }
        for (k, x) in [
            ("area", f.area),
            ("cl_delta", f.cl_delta),
            ("limit", f.limit),
            ("time_constant", f.time_constant),
        ] {
            v.push((format!("fin[{i}].{k}"), x));
        }
    }
    for (name, t) in &s.tables {
        for p in t {
            v.push((format!("tables.{name}"), p[0]));
            v.push((format!("tables.{name}"), p[1]));
        }
    }
    v.into_iter()
}

/// The inertia dyadic about the CG: symmetric positive definite.
fn inertia(i: &Inertia) -> Result<Matrix3<f64>, ModelError> {
    let m = match i {
        Inertia::Principal(d) => Matrix3::from_diagonal(&Vector3::from(*d)),
        Inertia::Full(rows) => Matrix3::from_fn(|r, c| rows[r][c]),
    };
    let symmetric = (m - m.transpose()).amax() <= 1e-12 * m.amax();
    if !m.iter().all(|v| v.is_finite()) || !symmetric || m.symmetric_eigenvalues().min() <= 0.0 {
        return Err(file_err(
            "rigid_body.inertia",
            "expected a symmetric positive definite inertia dyadic (kg m^2)",
        ));
    }
    Ok(m)
}

/// M_A from the SNAME diagonal (each derivative <= 0) or the whole matrix.
fn added_mass(a: &AddedMassSpec) -> Result<Matrix6<f64>, ModelError> {
    one_form(
        "added_mass.matrix",
        a.matrix.is_some(),
        &[a.X_udot, a.Y_vdot, a.Z_wdot, a.K_pdot, a.M_qdot, a.N_rdot],
    )?;
    if let Some(rows) = a.matrix {
        let m = Matrix6::from_fn(|r, c| rows[r][c]);
        if !m.iter().all(|v| v.is_finite()) || smallest_eigenvalue(&m) < -1e-12 * m.amax() {
            return Err(file_err(
                "added_mass.matrix",
                "expected a finite, positive semi-definite M_A",
            ));
        }
        return Ok(m);
    }
    let d = [a.X_udot, a.Y_vdot, a.Z_wdot, a.K_pdot, a.M_qdot, a.N_rdot];
    let names = ["X_udot", "Y_vdot", "Z_wdot", "K_pdot", "M_qdot", "N_rdot"];
    for (v, n) in d.iter().zip(names) {
        if !(v.is_finite() && *v <= 0.0) {
            return Err(file_err(
                format!("added_mass.{n}"),
                format!("expected a finite SNAME derivative <= 0 (M_A = -diag), got {v}"),
            ));
        }
    }
    Ok(Matrix6::from_diagonal(&-Vector6::from(d)))
}

/// `Err` at `key` when a table gives both its SNAME derivatives and the whole `matrix`.
fn one_form(key: &str, matrix: bool, derivatives: &[f64]) -> Result<(), ModelError> {
    if matrix && derivatives.iter().any(|v| *v != 0.0) {
        return Err(file_err(
            key,
            "give either the SNAME derivatives or `matrix`, not both",
        ));
    }
    Ok(())
}

/// Quadratic damping in SNAME signs, acting on `|nu_r| .* nu_r`.
#[derive(Debug, Clone, PartialEq)]
enum Quadratic {
    Diagonal(Vector6<f64>),
    Full(Box<Matrix6<f64>>),
}

/// `(D_l, D_q)` in SNAME signs: `tau_damp = D_l nu_r + D_q (|nu_r| .* nu_r)`.
fn damping(d: &DampingSpec) -> Result<(Matrix6<f64>, Quadratic), ModelError> {
    let l = &d.linear;
    one_form(
        "damping.linear.matrix",
        l.matrix.is_some(),
        &[l.X_u, l.Y_v, l.Z_w, l.K_p, l.M_q, l.N_r],
    )?;
    let linear = match l.matrix {
        Some(rows) => Matrix6::from_fn(|r, c| rows[r][c]),
        None => Matrix6::from_diagonal(&Vector6::new(l.X_u, l.Y_v, l.Z_w, l.K_p, l.M_q, l.N_r)),
    };
    if !linear.iter().all(|v| v.is_finite())
        || smallest_eigenvalue(&-linear) < -1e-12 * linear.amax()
    {
        return Err(file_err(
            "damping.linear",
            "expected non-negative damping: SNAME derivatives <= 0 (a matrix negative semi-definite)",
        ));
    }
    let q = &d.quadratic;
    one_form(
        "damping.quadratic.matrix",
        q.matrix.is_some(),
        &[q.X_uu, q.Y_vv, q.Z_ww, q.K_pp, q.M_qq, q.N_rr],
    )?;
    if let Some(rows) = q.matrix {
        let m = Matrix6::from_fn(|r, c| rows[r][c]);
        if !m.iter().all(|v| v.is_finite()) || smallest_eigenvalue(&-m) < -1e-12 * m.amax() {
            return Err(file_err(
                "damping.quadratic.matrix",
                "expected a finite, negative semi-definite matrix (SNAME signs)",
            ));
        }
        return Ok((linear, Quadratic::Full(Box::new(m))));
    }
    let quadratic = Vector6::new(q.X_uu, q.Y_vv, q.Z_ww, q.K_pp, q.M_qq, q.N_rr);
    let names = ["X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"];
    for (v, n) in quadratic.iter().zip(names) {
        if !(v.is_finite() && *v <= 0.0) {
            return Err(file_err(
                format!("damping.quadratic.{n}"),
                format!("expected a finite SNAME derivative <= 0, got {v}"),
            ));
        }
    }
    Ok((linear, Quadratic::Diagonal(quadratic)))
}

/// The thrusters and the allocation matrix from their geometry.
/// `W^-1/2 (K W^-1/2)^+`: the weighted pseudo-inverse of the allocation `K` with the
/// thrusters' weights `W`, by the SVD (so it holds where K has not full row rank, and is
/// `W^-1 K' (K W^-1 K')^-1`, MSS's `allocPseudoinverse`, where it has). With every weight
/// 1 it is K's Moore-Penrose pseudo-inverse.
fn weighted_pinv(k: &DMatrix<f64>, spec: &VehicleFile) -> Result<DMatrix<f64>, ModelError> {
    // (nalgebra's SVD refuses an empty matrix: a vehicle without thrusters.)
    if k.ncols() == 0 {
        return Ok(DMatrix::zeros(0, 6));
    }
    let scale: Vec<f64> = spec
        .thrusters
        .iter()
        .map(|t| t.weight.sqrt().recip())
        .collect();
    let mut scaled = k.clone();
    for (j, s) in scale.iter().enumerate() {
        scaled.column_mut(j).scale_mut(*s);
    }
    let mut pinv = scaled
        .pseudo_inverse(1e-12)
        .map_err(|e| file_err("thruster", e.to_string()))?;
    for (i, s) in scale.iter().enumerate() {
        pinv.row_mut(i).scale_mut(*s);
    }
    Ok(pinv)
}

fn thrusters(spec: &VehicleFile) -> Result<(Vec<Thruster>, DMatrix<f64>), ModelError> {
    let n = spec.thrusters.len();
    if n > MAX_THRUSTERS {
        return Err(file_err(
            "thruster",
            format!("{n} thrusters; at most {MAX_THRUSTERS}"),
        ));
    }
    let mut k = DMatrix::zeros(6, n);
    let mut built = Vec::with_capacity(n);
    for (i, t) in spec.thrusters.iter().enumerate() {
        let key = |field: &str| format!("thruster[{i}].{field}");
        if let Some(j) = spec.thrusters[..i].iter().position(|o| o.name == t.name) {
            return Err(file_err(
                key("name"),
                format!(
                    "the name `{}` is thruster[{j}]'s too: names must differ",
                    t.name
                ),
            ));
        }
        let d = Vector3::from(t.direction);
        // (Every number is finite here: spec_numbers checked them first.)
        if d.norm() <= 1e-9 {
            return Err(file_err(key("direction"), "expected a nonzero direction"));
        }
        let d = d / d.norm();
        let r = Vector3::from(t.position);
        let moment = r.cross(&d);
        k.set_column(
            i,
            &DVector::from_column_slice(&[d.x, d.y, d.z, moment.x, moment.y, moment.z]),
        );
        if t.limits[0] >= t.limits[1] {
            return Err(file_err(
                key("limits"),
                "expected [min, max] with min < max",
            ));
        }
        if t.time_constant < 0.0 {
            return Err(file_err(
                key("time_constant"),
                "expected a time constant >= 0 s",
            ));
        }
        if !(t.weight > 0.0 && t.weight.is_finite()) {
            return Err(file_err(
                key("weight"),
                format!("expected an allocation weight > 0, got {}", t.weight),
            ));
        }
        built.push(Thruster {
            limits: t.limits,
            time_constant: t.time_constant,
            curve: curve(&t.thrust, &spec.tables, &key("thrust"))?,
        });
    }
    Ok((built, k))
}

/// The fins, checked: a nonzero lift direction, area, lift slope and limit > 0; thrusters
/// and fins together fit the command slots.
fn fins(spec: &VehicleFile, thrusters: usize) -> Result<Vec<Fin>, ModelError> {
    if thrusters + spec.fins.len() > MAX_THRUSTERS {
        return Err(file_err(
            "fin",
            format!(
                "{thrusters} thrusters and {} fins; at most {MAX_THRUSTERS} actuators",
                spec.fins.len()
            ),
        ));
    }
    let mut out = Vec::with_capacity(spec.fins.len());
    for (j, f) in spec.fins.iter().enumerate() {
        let key = |field: &str| format!("fin[{j}].{field}");
        let lift = Vector3::from(f.lift);
        // (Every number is finite here: spec_numbers checked them first.)
        if lift.norm() <= 1e-9 {
            return Err(file_err(key("lift"), "expected a nonzero lift direction"));
        }
        let area = positive(&key("area"), f.area)?;
        let cl = positive(&key("cl_delta"), f.cl_delta)?;
        let limit = positive(&key("limit"), f.limit)?;
        if f.time_constant < 0.0 {
            return Err(file_err(
                key("time_constant"),
                "expected a time constant >= 0 s",
            ));
        }
        out.push(Fin {
            position: Vector3::from(f.position),
            lift: lift / lift.norm(),
            gain: 0.5 * spec.rho * area * cl,
            limit,
            time_constant: f.time_constant,
        });
    }
    Ok(out)
}

/// A thrust curve: `k` (and `k_astern`) > 0, or a named table increasing in both columns.
fn curve(
    c: &ThrustCurve,
    tables: &std::collections::BTreeMap<String, Vec<[f64; 2]>>,
    key: &str,
) -> Result<Curve, ModelError> {
    match (c.k, &c.table) {
        (Some(k), None) => Ok(Curve::Quadratic {
            k: positive(&format!("{key}.k"), k)?,
            k_astern: positive(&format!("{key}.k_astern"), c.k_astern.unwrap_or(k))?,
        }),
        (None, Some(name)) => {
            let t = tables.get(name).ok_or_else(|| {
                file_err(
                    format!("{key}.table"),
                    format!(
                        "no table `{name}` in [tables] (it has: {})",
                        tables.keys().cloned().collect::<Vec<_>>().join(", ")
                    ),
                )
            })?;
            let increasing = t.windows(2).all(|w| w[1][0] > w[0][0] && w[1][1] > w[0][1]);
            if t.len() < 2 || !increasing {
                return Err(file_err(
                    format!("tables.{name}"),
                    "expected at least two [command, thrust] rows, both increasing",
                ));
            }
            Ok(Curve::Table(t.clone()))
        }
        _ => Err(file_err(key, "give either `k` (T = k n|n|) or `table`")),
    }
}

/// Names of the thruster states (`a_1` ..), as const for the [`Vehicle`] trait.
const STATE_NAMES: [&str; 24] = [
    "u", "v", "w", "p", "q", "r", "x", "y", "z", "phi", "theta", "psi", "a_1", "a_2", "a_3", "a_4",
    "a_5", "a_6", "a_7", "a_8", "a_9", "a_10", "a_11", "a_12",
];
const COMMAND_NAMES: [&str; MAX_THRUSTERS] = [
    "c_1", "c_2", "c_3", "c_4", "c_5", "c_6", "c_7", "c_8", "c_9", "c_10", "c_11", "c_12",
];

impl Vehicle for FileVehicle {
    type State = FileState;
    type Command = FileCommand;
    const NAME: &'static str = "file";
    const STATE_NAMES: &'static [&'static str] = &STATE_NAMES;
    const COMMAND_NAMES: &'static [&'static str] = &COMMAND_NAMES;

    fn mass_matrix(&self) -> Matrix6<f64> {
        self.m
    }

    /// `x_dot = [nu_c_dot + M^-1 (K T(a) + D(nu_r) - C nu_r - g); J(eta) nu;
    /// (c - a) / T_a]`, the current turned by the whole attitude.
    ///
    /// # Source
    /// \[Fossen2021\] Eq. 6.2 with Sec. 10.3 (relative velocity), Eq. 4.6, Sec. 11.2.1.
    fn xdot(
        &self,
        x: &FileState,
        u: &FileCommand,
        current: &Current,
    ) -> Result<FileState, ModelError> {
        // A saturation would turn a NaN command into a limit: refuse it instead.
        if let Some(i) = (0..self.actuator_count()).find(|&i| !u[i].is_finite()) {
            return Err(ModelError::OutsideValidity {
                vehicle: Self::NAME,
                quantity: COMMAND_NAMES[i],
                value: u[i],
                valid: "a finite thruster command",
            });
        }
        let nu: Vector6<f64> = x.fixed_rows::<6>(0).into();
        let omega = Vector3::new(x[3], x[4], x[5]);
        let trig = EulerTrig::new(x[9], x[10], x[11]);
        let (nu_c, nu_c_dot) = current.body(CurrentFrame::Full, &trig, x[11], &omega);
        let nu_r = nu - nu_c;
        let a = self.acting(x, u);
        let tau = self.wrench(&a) + self.fin_wrench(&a, nu_r[0]);
        let g = g_eta_trig(
            self.weight,
            self.buoyancy,
            trig.sphi,
            trig.cphi,
            trig.sth,
            trig.cth,
            &self.r_g,
            &self.r_b,
        );
        let rhs = tau + self.damping(&nu_r) - self.coriolis(&omega, &nu_r) * nu_r - g;
        let nu_dot = nu_c_dot + self.m_inv * rhs;
        let eta_dot = eta_dot_trig(&trig, &Nu(nu))?;
        let mut xdot = FileState::zeros();
        xdot.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        xdot.fixed_rows_mut::<6>(6).copy_from(&eta_dot);
        for (i, (lag, limits)) in self.lags().enumerate() {
            if lag > 0.0 {
                let c = satlim(u[i], limits[0], limits[1]);
                xdot[12 + i] = (c - x[12 + i]) / lag;
            }
        }
        check_finite(Self::NAME, Self::STATE_NAMES, xdot)
    }
}
