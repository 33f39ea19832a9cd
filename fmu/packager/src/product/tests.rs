use super::*;

/// The documentation plot of RotorAuxBearing is the real default run: the rotor runs into
/// the race (η ≈ 1, linear amplitude 2.8 c) and settles into forward synchronous full
/// annular rub (docs/model.md row 9: whirl ratio 1), so the last samples show N > 0 and ψ'/Ω ≈ 1.
#[test]
fn the_rotor_default_run_ends_in_forward_rub() {
    let p = &ROTOR_AUX_BEARING;
    let series = (p.default_run)(&p.interface.info, p.plot_outputs).unwrap();
    assert_eq!(series.time.len(), 501, "0 to 0.5 s every 1 ms");
    let column = |name: &str| &series.columns.iter().find(|c| c.0 == name).unwrap().1;
    assert!(*column("contact.N").last().unwrap() > 0.0);
    let ratio = *column("whirl.ratio").last().unwrap();
    assert!((ratio - 1.0).abs() < 1e-3, "whirl ratio {ratio}");
}

#[test]
fn the_controller_default_run_holds_zero_force_for_a_centred_sensor() {
    let p = &AMB_CONTROLLER;
    let series = (p.default_run)(&p.interface.info, p.plot_outputs).unwrap();
    let force = &series.columns.iter().find(|c| c.0 == "amb.Fx").unwrap().1;
    assert!(
        force.iter().all(|&f| f == 0.0),
        "sensor at the set point: no force"
    );
}
