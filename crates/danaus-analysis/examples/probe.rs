use danaus_analysis::floquet::*;
use danaus_analysis::shooting::*;
use danaus_dynamics::integrate::{State, IntegratorOptions};
use danaus_dynamics::{DynamicsOptions, Multibody, PositionModel};
use danaus_kinematics::FlightKinematics;
use danaus_lie::Vec3;
use danaus_morphology::Insect;
fn main() {
    let body = Multibody::new(&Insect::monarch(), DynamicsOptions::default()).unwrap();
    let k = FlightKinematics::monarch_paper();
    let model = PositionModel::new(body, k.clone(), k.clone());
    let y0 = PositionModel::<FlightKinematics, FlightKinematics>::state(&Vec3::zeros(), &Vec3::new(1.34339360, 0.0, -1.11565963));
    for rtol in [1e-8, 1e-10, 1e-12] {
        let integ = IntegratorOptions::adaptive(rtol, rtol * 1e-2);
        for rs in [1e-4, 1e-6] {
            let map = PoincareMap::new(&model, 0.0, k.period(), (3..6).map(Coordinate::Vector).collect(),
                vec!["a".into(), "b".into(), "c".into()], State::<0, 6>::identity(), integ).unwrap().with_rhs_step(rs);
            let (_, a) = map.jacobian_variational::<15>(&y0).unwrap();
            println!("rtol {rtol} var rhs_step {rs}: {:.7} {:.7} {:.7}", a[(0,0)], a[(0,2)], a[(2,2)]);
        }
        let map = PoincareMap::new(&model, 0.0, k.period(), (3..6).map(Coordinate::Vector).collect(),
            vec!["a".into(), "b".into(), "c".into()], State::<0, 6>::identity(), integ).unwrap();
        for h in [1e-3, 1e-4, 1e-5] {
            let (_, a) = map.jacobian_central(&y0, h).unwrap();
            println!("rtol {rtol} central h {h}: {:.7} {:.7} {:.7}", a[(0,0)], a[(0,2)], a[(2,2)]);
        }
    }
}
