use bike_core::*;
fn main() {
    let mut p = Parameters::benchmark();
    let vals = [("w",1.252202525398188),("c",-0.01949327715844406),("lam",0.28618134493216996),("rR",0.25),("mR",2.209402469258266),("IRxx",0.06904382716432081),("IRyy",0.08285259259718497),("xB",0.36801513325457386),("zB",-1.0472571772918295),("mB",85.05359233907826),("IBxx",2.1334815877274504),("IByy",4.425081609013669),("IBzz",6.09160002128622),("IBxz",-0.7390218313331169),("xH",1.1547188781013686),("zH",-0.8368238900109537),("mH",7.839891860423562),("IHxx",0.020000000000000004),("IHyy",0.0020000000000000005),("IHzz",0.020000000000000004),("IHxz",0.0),("rF",0.3705174399863614),("mF",1.0),("IFxx",0.06864158666702345),("IFyy",0.08236990400042814)];
    for (k,v) in vals { p.set(k,v).unwrap(); }
    let m = LinearModel::new(&p).unwrap();
    let speeds = "0:12:0.02".parse::<SpeedGrid>().unwrap().speeds().unwrap();
    let s = m.eigen_sweep(&speeds).unwrap();
    let c = s.critical_speeds().unwrap();
    println!("{:#?}", c);
    for i in 330..352 { println!("{:.2} {:?}", speeds[i], s.eigenvalues[i].map(|l| (format!("{:.4}",l.re), format!("{:.4}",l.im)))); }
}
