use gaswalk::evaluate::EvalSettings;
fn main() {
    let p = std::env::args().nth(1).unwrap();
    let g = gaswalk::genome::read_genome_file(std::path::Path::new(&p)).unwrap();
    let s = EvalSettings::default();
    let r = gaswalk::replay::replay(&g, &s, 800);
    println!("fitness {} ended {:?}", r.fitness, r.ended_at);
    for x in r.samples.iter().step_by(20) {
        println!("t {:5.2} x {:7.3} z {:6.3} pitch {:6.2} hips {:6.2} {:6.2} knees {:6.2} {:6.2} feet ({:6.2},{:6.3}) ({:6.2},{:6.3}) c {:?} xd {:6.2} st {}", x.t, x.q[0], x.q[1], x.q[2], x.q[3], x.q[4], x.q[5], x.q[6], x.foot[0], x.foot[1], x.foot[2], x.foot[3], x.contact, x.qd[0], x.status);
    }
}
