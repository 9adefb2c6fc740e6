use danaus_analysis::floquet::*;
fn main() {
    let o = FloquetOptions::default();
    let m = if std::env::args().nth(1).as_deref() == Some("62") { OrbitModel::Thorax } else { OrbitModel::Position };
    match analyse(&FloquetProblem::monarch(m), &o) {
        Ok(r) => println!("{}", r.render_table()),
        Err(e) => println!("{e}"),
    }
    if std::env::args().nth(2).is_some() {
        let r = danaus_analysis::abdomen::study(&danaus_analysis::abdomen::AbdomenStudyInput::monarch()).unwrap();
        println!("{}", r.render_table());
    }
}
