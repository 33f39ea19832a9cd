//! The FMUs this packager builds: everything it needs of each, from the FMU's own crate
//! (its interface, from which both modelDescription.xml files are rendered, and the GUID its
//! library checks) plus its documentation texts.

use fmi_core::{CoSimModel, StepResult};
use model_description::{BaseType, Interface, ModelInfo};

use crate::plot::Series;

use crate::archive::{CONTROLLER_LICENSE_TXT, ROTOR_LICENSE_TXT, TWO_PLANES_LICENSE_TXT};
use crate::documentation::ROTOR_EQUATIONS;

/// One FMU of the project.
pub struct Product {
    /// The variable table and the rest of the description.
    pub interface: Interface,
    /// The GUID compiled into the FMU's library (the interface's, computed at its build).
    pub guid: &'static str,
    /// HTML of the "Equations" section of documentation/index.html.
    pub equations_html: &'static str,
    /// The end of the default-experiment sentence: what the run starts from.
    pub experiment_note: &'static str,
    pub license_txt: &'static str,
    /// The outputs plotted in documentation/index.html.
    pub plot_outputs: &'static [&'static str],
    /// Runs the default experiment of the FMU's own model (the code the shared library is
    /// built from) and samples `plot_outputs`.
    pub default_run: fn(&ModelInfo, &[&str]) -> Result<Series, String>,
}

impl Product {
    pub fn model_identifier(&self) -> &'static str {
        self.interface.info.model_identifier
    }

    /// The FMI 2.0 modelDescription.xml, stamped `generation_time`.
    pub fn model_description_xml(&self, generation_time: &str) -> String {
        self.interface.fmi2_xml(generation_time)
    }

    /// The FMI 3.0 modelDescription.xml, stamped `generation_time`: the same table, the FMI
    /// 2.0 GUID as `instantiationToken`.
    pub fn model_description_fmi3_xml(&self, generation_time: &str) -> String {
        self.interface.fmi3_xml(generation_time)
    }
}

pub const ROTOR_AUX_BEARING: Product = Product {
    interface: rotor_aux_bearing::interface::INTERFACE,
    guid: rotor_aux_bearing::GUID,
    equations_html: ROTOR_EQUATIONS,
    experiment_note: "all parameters and inputs at their defaults, starting from rest at the \
                      bearing centre.",
    license_txt: ROTOR_LICENSE_TXT,
    plot_outputs: &["rotor.x", "rotor.y", "contact.N", "whirl.ratio"],
    default_run: default_run::<rotor_aux_bearing::adapter::RotorFmu>,
};

pub const AMB_CONTROLLER: Product = Product {
    interface: amb_controller::interface::INTERFACE,
    guid: amb_controller::GUID,
    equations_html: CONTROLLER_EQUATIONS,
    experiment_note: "all parameters at their defaults and the sensor inputs held at 0 (the \
                      closed loop with RotorAuxBearing is described in docs/closed-loop.md of \
                      the project).",
    license_txt: CONTROLLER_LICENSE_TXT,
    plot_outputs: &["amb.Fx", "amb.Fy", "drive.Omega"],
    default_run: default_run::<amb_controller::AmbController>,
};

pub const ROTOR_TWO_BEARINGS: Product = Product {
    interface: rotor_two_bearings::interface::INTERFACE,
    guid: rotor_two_bearings::GUID,
    equations_html: TWO_PLANES_EQUATIONS,
    experiment_note: "all parameters and inputs at their defaults (AMBs on, gravity off), \
                      starting from rest on the centred axis.",
    license_txt: TWO_PLANES_LICENSE_TXT,
    plot_outputs: &["rotor.x", "rotor.y", "bearingA.x", "bearingB.x"],
    default_run: default_run::<rotor_two_bearings::RotorTwoBearings>,
};

/// Every product, by model identifier.
pub const ALL: [&Product; 3] = [&ROTOR_AUX_BEARING, &AMB_CONTROLLER, &ROTOR_TWO_BEARINGS];

pub fn by_identifier(identifier: &str) -> Option<&'static Product> {
    ALL.iter()
        .copied()
        .find(|p| p.model_identifier() == identifier)
}

const TWO_PLANES_EQUATIONS: &str = r#"
<h2>Equations</h2>
<p>The rigid rotor in two bearing planes (small tilts; the project's docs/two-planes.md): the
geometric axis at the mass centre's plane (x, y) and the tilts (&beta;<sub>x</sub>,
&beta;<sub>y</sub>), the axis at station z being u(z) = (x + z &beta;<sub>y</sub>, y &minus; z
&beta;<sub>x</sub>). With the station forces F<sub>k</sub> at z<sub>k</sub> (the AMBs A and B,
the auxiliary bearings A and B), the unbalance forces and moments, and gravity:</p>
<pre>
m (x'', y'')                     = &Sigma; F_k + F_u + (0, &minus;m g)
I_t &beta;_x'' + I_p (&Omega; &beta;_y)' = &minus;&Sigma; z_k F_ky + M_ux
I_t &beta;_y'' &minus; I_p (&Omega; &beta;_x)' =  &Sigma; z_k F_kx + M_uy
&theta;' = &Omega;                       (&Omega; = drive.Omega, prescribed)
</pre>
<p>Each AMB is a spring&ndash;damper k, d at its station (switched off by
<code>ambA.active</code> = false) plus the external force <code>ambA.Fx</code>,
<code>ambA.Fy</code>. Each auxiliary bearing is RotorAuxBearing's contact (Hertz with
Hunt&ndash;Crossley damping or linear, regularised Coulomb friction, fixed mount and race) at
its station. Every contact onset and loss is located inside the communication step; the inputs
are held over a step.</p>
"#;

const CONTROLLER_EQUATIONS: &str = r#"
<h2>Equations</h2>
<p>Per axis (x and y alike), with the error e = x<sub>0</sub> − <code>sensor.x</code>
(resp. y<sub>0</sub> − <code>sensor.y</code>), the command is the PID law with a first-order
filtered derivative, kp + ki/s + kd s/(T<sub>f</sub> s + 1), clipped to ±F<sub>max</sub>:</p>
<pre>
u = kp e + ki I + kd (e − z) / T<sub>f</sub>,     I' = e,     z' = (e − z) / T<sub>f</sub>
F = min(max(u, −F<sub>max</sub>), F<sub>max</sub>)            (F = 0 from the first communication point t ≥ tFail on)
</pre>
<h3>Inside a communication step</h3>
<p>The inputs are held at the values set for the step's start (zero-order hold) and the states
are integrated exactly for that held error:
I(t+h) = I(t) + e h, z(t+h) = e + (z(t) − e) exp(−h/T<sub>f</sub>); the result does not depend on
how the importer subdivides time. The outputs at a communication point are the law evaluated
with the states there and the inputs set there (direct feedthrough: <code>amb.Fx</code> depends
on <code>sensor.x</code>, <code>amb.Fy</code> on <code>sensor.y</code>). The integrator is held
over a step whose start command is saturated with e driving it further (anti-windup). Until
the first step z follows e, so the first measurement causes no derivative kick. From tFail on
(power loss) the forces are 0 and the states frozen.</p>
<h3>Drive speed command</h3>
<p><code>drive.Omega</code> is <code>drive.OmegaStart</code> until <code>ramp.tStart</code>, then a linear
ramp to <code>drive.OmegaEnd</code> at <code>ramp.tEnd</code>, then constant; it is sampled at the communication points.</p>
<p><code>drive.torque</code> makes the rotor follow that command when the rotor runs in torque mode:
a PI speed loop on <code>sensor.Omega</code> with the feed-forward <code>drive.Ip</code> times the
command's slope, T = sat(kp e + ki ∫e dt + Ip Ω<sub>cmd</sub>'), limited to
<code>drive.torqueMax</code> with the same anti-windup (<code>drive.saturated</code>), 0 from tFail on.</p>
<h3>Connecting it to RotorAuxBearing</h3>
<pre>
RotorAuxBearing.rotor.x      → AmbController.sensor.x
RotorAuxBearing.rotor.y      → AmbController.sensor.y
AmbController.amb.Fx         → RotorAuxBearing.amb.Fx
AmbController.amb.Fy         → RotorAuxBearing.amb.Fy
AmbController.drive.Omega    → RotorAuxBearing.drive.Omega
RotorAuxBearing: amb.active = false (the controller replaces the internal spring–damper)
</pre>
<p>For the joint power failure of AMB and drive, run the rotor in torque mode
(<code>drive.mode = torque</code>) and replace the <code>drive.Omega</code> link by the speed loop:</p>
<pre>
AmbController.drive.torque   → RotorAuxBearing.drive.torque
RotorAuxBearing.rotor.Omega  → AmbController.sensor.Omega
</pre>
<p>From tFail on the torque command is 0 together with the forces.</p>
<p>The rotor's AMB force input is a pure force: the negative stiffness of a real magnetic bearing
is not modelled, so kp is the net bearing stiffness.</p>
"#;

/// The default experiment (start, stop, step and tolerance of modelDescription.xml) through
/// the model's Co-Simulation interface, sampled every 10 communication steps.
fn default_run<M: CoSimModel>(info: &ModelInfo, outputs: &[&str]) -> Result<Series, String> {
    let exp = &info.default_experiment;
    let vrs = outputs
        .iter()
        .map(|name| {
            M::variables()
                .iter()
                .find(|v| v.name == *name && v.base_type == BaseType::Real)
                .map(|v| v.value_reference)
                .ok_or_else(|| format!("{name} is not a Real variable of {}", M::MODEL_IDENTIFIER))
        })
        .collect::<Result<Vec<u32>, String>>()?;
    let mut model = M::new();
    model.setup_experiment(exp.start_time, Some(exp.tolerance));
    model.exit_initialization()?;
    let steps = ((exp.stop_time - exp.start_time) / exp.step_size).round() as usize;
    let mut series = Series {
        time: Vec::new(),
        columns: outputs
            .iter()
            .map(|n| (n.to_string(), Vec::new()))
            .collect(),
    };
    let mut silent = |_: fmi_core::LogCategory, _: &str| {};
    for k in 0..=steps {
        let t = exp.start_time + k as f64 * exp.step_size;
        if k % 10 == 0 {
            series.time.push(t);
            for (column, &vr) in series.columns.iter_mut().zip(&vrs) {
                column.1.push(model.get_real(vr));
            }
        }
        if k < steps {
            match model.do_step(t, exp.step_size, &mut silent) {
                StepResult::Ok => {}
                other => {
                    return Err(format!(
                        "the default experiment stopped at t = {t} s: {other:?}"
                    ))
                }
            }
        }
    }
    Ok(series)
}

#[cfg(test)]
mod tests;
