//! `fathom.Vehicle`: a registry vehicle with the scene's parameter names and checks, its
//! `xdot` over many states at once, its trim and its linearization.

use std::collections::BTreeMap;
use std::path::PathBuf;

use fathom::model::linearize::{LinearModel, RIGID_BODY_STATES, linearize, trim};
use fathom::model::vehicles::VehicleVisitor;
use fathom::model::{AnyVehicle, BuiltIn, Current, ModelError, Physics, StateVector};
use fathom::scene::{SceneSource, VehicleKind, VehicleSpec};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use crate::arrays::{matrix, to_numpy, vector, with_rows};
use crate::errors::{scene_error, value_error};

/// A vehicle model of the registry (`fathom.vehicle_names()` lists them).
///
/// `Vehicle("remus100", physics="mss", file=None, **params)`: `params` override the
/// vehicle's parameters by their scene names (`Z_w`, `weight`, ...), checked as a scene's
/// `[vehicle.params]` are; `physics` is `"mss"` (reproduce MSS), `"corrected"`, or a list of
/// correction names; `file` is the vehicle file of `"file"` (default: the shipped
/// BlueROV2 Heavy).
#[pyclass(module = "fathom._fathom", frozen)]
pub struct Vehicle {
    inner: AnyVehicle,
}

/// The names of the vehicles, with one line on each: `[(name, description), ...]`.
#[pyfunction]
pub fn vehicle_names() -> Vec<(&'static str, &'static str)> {
    VehicleKind::ALL
        .iter()
        .map(|k| (k.name(), k.description()))
        .collect()
}

fn physics_of(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Physics> {
    let Some(obj) = obj else {
        return Ok(Physics::Mss);
    };
    if obj.is_instance_of::<PyString>() {
        let s: String = obj.extract()?;
        return match s.as_str() {
            "mss" => Ok(Physics::Mss),
            "corrected" => Ok(Physics::Corrected),
            other => Err(value_error(format!(
                "physics must be \"mss\", \"corrected\" or a list of correction names, got {other:?}"
            ))),
        };
    }
    let names: Vec<String> = obj.extract().map_err(|_| {
        value_error("physics must be \"mss\", \"corrected\" or a list of correction names")
    })?;
    Ok(Physics::Only(names))
}

/// Layout of a vehicle: state and command names.
struct Layout;
impl VehicleVisitor for Layout {
    type Output = (&'static [&'static str], &'static [&'static str]);
    fn visit<V: BuiltIn>(self, _v: &V) -> Self::Output {
        (V::STATE_NAMES, V::COMMAND_NAMES)
    }
}

/// `xdot` row by row: states `x`, commands `u` (one row for all when `u_stride` is 0),
/// currents (one for all, or one per row). Rows are independent, so blocks of them are
/// evaluated in parallel (rayon) into their own slots of the output: the same numbers on
/// any number of threads.
struct XdotRows<'a> {
    x: &'a [f64],
    u: &'a [f64],
    u_stride: usize,
    currents: &'a [Current],
    count: usize,
}

/// Rows per parallel block (a block is some 0.3 ms of work).
const BLOCK: usize = 1024;

impl XdotRows<'_> {
    /// Rows `first..first + out.len() / n` into `out`.
    fn block<V: BuiltIn>(
        &self,
        v: &V,
        first: usize,
        out: &mut [f64],
    ) -> Result<(), (usize, ModelError)> {
        let (n, m) = (V::State::DIM, V::Command::DIM);
        for (j, dst) in out.chunks_exact_mut(n).enumerate() {
            let i = first + j;
            let mut x = V::State::zeros();
            x.as_mut_slice()
                .copy_from_slice(&self.x[i * n..(i + 1) * n]);
            let mut u = V::Command::zeros();
            let k = i * self.u_stride;
            u.as_mut_slice().copy_from_slice(&self.u[k..k + m]);
            let c = self.currents[if self.currents.len() == 1 { 0 } else { i }];
            let d = v.xdot(&x, &u, &c).map_err(|e| (i, e))?;
            dst.copy_from_slice(d.as_slice());
        }
        Ok(())
    }
}

impl VehicleVisitor for XdotRows<'_> {
    type Output = Result<Vec<f64>, (usize, ModelError)>;
    fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
        use rayon::prelude::*;
        let n = V::State::DIM;
        let mut out = vec![0.0; self.count * n];
        let failures: Vec<(usize, ModelError)> = out
            .par_chunks_mut(BLOCK * n)
            .enumerate()
            .filter_map(|(b, chunk)| self.block(v, b * BLOCK, chunk).err())
            .collect();
        // The first bad row, whichever thread met it.
        match failures.into_iter().min_by_key(|(i, _)| *i) {
            Some(e) => Err(e),
            None => Ok(out),
        }
    }
}

/// `current=`: none, `(speed m/s, direction rad, vertical m/s)`, or one such row per state.
fn currents(obj: Option<&Bound<'_, PyAny>>, count: usize) -> PyResult<Vec<Current>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(vec![Current::NONE]);
    };
    with_rows(obj, "current (speed, direction, vertical)", 3, |rows| {
        if !rows.single && rows.count != count {
            return Err(value_error(format!(
                "current has {} rows for {count} states",
                rows.count
            )));
        }
        Ok(rows
            .data
            .chunks_exact(3)
            .map(|c| Current {
                speed: c[0],
                direction: c[1],
                vertical: c[2],
            })
            .collect())
    })
}

/// A linear model as a dict of numpy arrays and names.
fn linear_model<'py>(py: Python<'py>, m: &LinearModel) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("A", matrix(py, &m.a))?;
    d.set_item("b", vector(py, m.b.as_slice()))?;
    d.set_item("c", vector(py, m.c.as_slice()))?;
    d.set_item("states", PyList::new(py, &m.states)?)?;
    d.set_item("input", m.input)?;
    d.set_item("output", m.output)?;
    d.set_item("eigenvalues", m.eigenvalues())?;
    Ok(d)
}

/// Trim and linearize, as dicts.
struct TrimAndLinearize<'py> {
    py: Python<'py>,
    speed: f64,
    depth: f64,
    linearize: bool,
}

impl<'py> VehicleVisitor for TrimAndLinearize<'py> {
    type Output = PyResult<Bound<'py, PyDict>>;
    fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
        let py = self.py;
        let t = trim(v, self.speed, self.depth).map_err(|e| value_error(e.to_string()))?;
        let d = PyDict::new(py);
        if !self.linearize {
            d.set_item("speed", t.speed)?;
            d.set_item("depth", t.depth)?;
            d.set_item("n_rpm", t.n_rpm)?;
            for (k, val) in [
                ("w", t.w),
                ("theta", t.theta),
                ("delta_s", t.delta_s),
                ("v", t.v),
                ("phi", t.phi),
                ("delta_r", t.delta_r),
            ] {
                d.set_item(k, val)?;
            }
            d.set_item("x", vector(py, t.x.as_slice()))?;
            d.set_item("u", vector(py, t.u.as_slice()))?;
            return Ok(d);
        }
        let lin = linearize(v, &t).map_err(|e| value_error(e.to_string()))?;
        d.set_item("speed", lin.speed)?;
        d.set_item("states", PyList::new(py, RIGID_BODY_STATES)?)?;
        d.set_item("inputs", PyList::new(py, lin.input_names)?)?;
        d.set_item("A", matrix(py, &lin.a))?;
        d.set_item("B", matrix(py, &lin.b))?;
        d.set_item("b_n", vector(py, lin.bn.as_slice()))?;
        d.set_item("steering", linear_model(py, &lin.steering())?)?;
        let diving = lin.diving().map(|m| linear_model(py, &m)).transpose()?;
        d.set_item("diving", diving)?;
        let heave = lin
            .diving_with_heave()
            .map(|m| linear_model(py, &m))
            .transpose()?;
        d.set_item("diving_with_heave", heave)?;
        let paper = match v.paper_models(self.speed, t.n_rpm) {
            Some(p) => {
                let pd = PyDict::new(py);
                pd.set_item("steering", linear_model(py, &p.steering)?)?;
                pd.set_item("diving", linear_model(py, &p.diving)?)?;
                Some(pd)
            }
            None => None,
        };
        d.set_item("paper", paper)?;
        Ok(d)
    }
}

/// The parameters as JSON text.
struct ParamsJson;
impl VehicleVisitor for ParamsJson {
    type Output = Result<String, serde_json::Error>;
    fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
        serde_json::to_string(v.params())
    }
}

/// The mass matrix.
struct Mass;
impl VehicleVisitor for Mass {
    type Output = nalgebra::Matrix6<f64>;
    fn visit<V: BuiltIn>(self, v: &V) -> Self::Output {
        v.mass_matrix()
    }
}

/// The definition of a file vehicle, read from `file` (errors at its line and key).
fn definition(
    py: Python<'_>,
    kind: VehicleKind,
    file: Option<PathBuf>,
) -> PyResult<Option<fathom::model::vehicles::file::VehicleFile>> {
    let Some(path) = file else {
        return Ok(None);
    };
    if kind != VehicleKind::File {
        return Err(value_error(format!(
            "file= is for the \"file\" vehicle, not \"{kind}\""
        )));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| {
        crate::errors::SceneError::new_err(format!("cannot read {}: {e}", path.display()))
    })?;
    SceneSource::new(&path, text)
        .vehicle_file()
        .map(Some)
        .map_err(|e| scene_error(py, &e))
}

#[pymethods]
impl Vehicle {
    #[new]
    #[pyo3(signature = (name, *, physics = None, file = None, **params))]
    fn new(
        py: Python<'_>,
        name: &str,
        physics: Option<&Bound<'_, PyAny>>,
        file: Option<PathBuf>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let model = VehicleKind::from_name(name).ok_or_else(|| {
            value_error(format!(
                "no vehicle `{name}`; the vehicles are: {}",
                VehicleKind::NAMES.join(", ")
            ))
        })?;
        let mut overrides = BTreeMap::new();
        for (k, v) in params.iter().flat_map(|d| d.iter()) {
            let key: String = k.extract()?;
            let value: f64 = v
                .extract()
                .map_err(|_| value_error(format!("parameter `{key}` must be a number")))?;
            overrides.insert(key, value);
        }
        let spec = VehicleSpec {
            model,
            physics: physics_of(physics)?,
            params: overrides,
            initial: Default::default(),
            file: None,
            definition: definition(py, model, file)?,
        };
        // A parameter or file the vehicle cannot take names its key: a ValueError.
        let inner = fathom::sim::plan::vehicle_of(&spec).map_err(|e| value_error(e.to_string()))?;
        Ok(Self { inner })
    }

    /// The vehicle's name (`nps-auv2`, ...).
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    /// Names of the state components, in order (as MSS and the reference CSVs).
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        self.inner.visit(Layout).0.to_vec()
    }

    /// Names of the command components, in order.
    #[getter]
    fn command_names(&self) -> Vec<&'static str> {
        self.inner.visit(Layout).1.to_vec()
    }

    /// The parameters, by name (what keyword arguments and a scene's `[vehicle.params]`
    /// override).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self
            .inner
            .visit(ParamsJson)
            .map_err(|e| value_error(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The 6x6 mass matrix `M = M_RB + M_A`.
    fn mass_matrix(&self, py: Python<'_>) -> Py<PyAny> {
        matrix(py, &self.inner.visit(Mass))
    }

    /// The state derivative `x_dot = f(x, u, current)`, as MSS computes it.
    ///
    /// `x`: one state `(n,)` or states `(N, n)`; `u`: one command `(m,)` (for every state)
    /// or `(N, m)`; `current`: None, `(speed m/s, direction rad, vertical m/s)` or `(N, 3)`.
    /// Returns the shape of `x`. Evaluated in Rust, without the GIL.
    #[pyo3(signature = (x, u, current = None))]
    fn xdot(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        u: &Bound<'_, PyAny>,
        current: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let (states, commands) = self.inner.visit(Layout);
        let (n, m) = (states.len(), commands.len());
        with_rows(x, "x", n, |xs| {
            with_rows(u, "u", m, |us| {
                if !us.single && us.count != xs.count {
                    return Err(value_error(format!(
                        "u has {} rows for {} states",
                        us.count, xs.count
                    )));
                }
                let currents = currents(current, xs.count)?;
                let job = XdotRows {
                    x: &xs.data,
                    u: &us.data,
                    u_stride: if us.single { 0 } else { m },
                    currents: &currents,
                    count: xs.count,
                };
                let vehicle = &self.inner;
                let out = py
                    .detach(|| vehicle.visit(job))
                    .map_err(|(row, e)| match xs.single {
                        true => value_error(e.to_string()),
                        false => value_error(format!("row {row}: {e}")),
                    })?;
                to_numpy(py, out, xs.count, n, xs.single)
            })
        })
    }

    /// The trim of straight and level flight at `speed` (m/s): the propeller (`n_rpm`),
    /// attitude and fin angles, and the full state `x` and command `u` that hold it.
    #[pyo3(signature = (speed, depth = 10.0))]
    fn trim<'py>(&self, py: Python<'py>, speed: f64, depth: f64) -> PyResult<Bound<'py, PyDict>> {
        self.inner.visit(TrimAndLinearize {
            py,
            speed,
            depth,
            linearize: false,
        })
    }

    /// The linearization at the trim at `speed`: `A` (12x12, `states`), `B` (12 x inputs,
    /// `inputs`), `b_n` (per rpm), and the plane models `steering` (`[v r psi]`), `diving`
    /// (`[q theta z]`, None for a surface vessel), `diving_with_heave`, and `paper` (the
    /// seed paper's eq. 14 and 19 where the vehicle has them), each a dict with `A`, `b`,
    /// `c`, `states`, `input`, `output` and `eigenvalues`.
    #[pyo3(signature = (speed, depth = 10.0))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        speed: f64,
        depth: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.inner.visit(TrimAndLinearize {
            py,
            speed,
            depth,
            linearize: true,
        })
    }

    fn __repr__(&self) -> String {
        format!("fathom.Vehicle({:?})", self.inner.name())
    }
}
