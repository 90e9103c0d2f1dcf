//! The eccentrically iced span of the twist's energy and output tests
//! (issue 21): a level 120 m span between dead-ends, 12 elements, with
//! torsion and ice whose mass centre sits 2 cm from the axis at ψ₀ = 30°.
//! Its weight twists the span statically (by −0.3 rad at mid-span by the
//! linear estimate), so at the static state the first moment couples the
//! twist with both translations. No `[wind]`, `[aero]`: free vibration; no
//! structural damping.

/// The case text after its title and before its `[solver]`.
pub const SPAN: &str = r#"
[conductor]
diameter = 0.03
mass_per_length = 1.6
ea = 1.0e8
torsional_stiffness = 800.0
polar_inertia = 3.0e-4
[ice]
mass_per_length = 0.8
diameter = 0.06
polar_inertia = 1.0e-3
eccentricity = 0.02
eccentricity_angle_deg = 30.0
[[support]]
x = 0.0
z = 30.0
kind = "dead-end"
[[support]]
x = 120.0
z = 30.0
kind = "dead-end"
[tension]
horizontal = 15000.0
[mesh]
elements_per_span = 12
[damping]
ratio = 0.0
"#;
