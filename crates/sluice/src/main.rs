//! The `sluice` command line.

use std::process::ExitCode;

const USAGE: &str = "sluice — gas–liquid–solid flow simulation

usage:
  sluice check SCENE.ron [SCENE.ron …]   validate scenes and print what each would model
  sluice help                          this text";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("check") if args.len() > 1 => {
            let mut ok = true;
            for path in &args[1..] {
                match sluice::check(path) {
                    Ok(plan) => println!("{plan}"),
                    Err(e) => {
                        eprintln!("{e}");
                        ok = false;
                    }
                }
            }
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Some("check") => {
            eprintln!("sluice check needs at least one scene file\n\n{USAGE}");
            ExitCode::from(2)
        }
        Some("help") | Some("--help") | Some("-h") => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        None => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
        Some(other) => {
            eprintln!("unknown command '{other}'\n\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
