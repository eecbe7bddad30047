//! Worlds the planning benchmarks share.

use imitate::task::{Task, TaskSpec};
use serde_json::json;

const TEXTURES: [&str; 10] =
    ["PAPER", "METAL", "GLASS", "STONE", "WOOD", "COTTON", "LEATHER", "DENIM", "TROPIC", "PLASTIC"];

/// Trash cleaning in the household with `pieces` pieces of GREEN trash (1 to 10, each of
/// another texture), a bin and an obstacle, every piece cleaned in the demonstration.
pub fn trash_task(pieces: usize) -> Task {
    let mut objects = vec![
        json!({"name": "Bin", "features": {"color": "BLACK", "texture": "PLASTIC"}, "mobility": "disposal"}),
        json!({"name": "Obstacle", "features": {"color": "RED", "texture": "WOOD"}, "mobility": "fixed"}),
    ];
    let (mut script, mut trash) = (Vec::new(), Vec::new());
    for (i, texture) in TEXTURES.iter().take(pieces).enumerate() {
        let name = format!("Trash{i}");
        objects
            .push(json!({"name": name, "features": {"color": "GREEN", "texture": texture}, "mobility": "carriable"}));
        script.extend([json!({"move": name}), json!({"grab": name}), json!({"move": "Bin"}), json!("drop")]);
        trash.push(name);
    }
    let spec = json!({
        "id": format!("trash-{}-objects", pieces + 2),
        "demonstration": {"scripted": {"environment": {"objects": objects}, "actions": script}},
        "environment": {"objects": objects},
        "reward": {"score": {"rule": "trash-cleaning", "trash": trash, "bin": "Bin", "per_piece": 80}},
    });
    let spec: TaskSpec = serde_json::from_value(spec).expect("a task file");
    spec.build().expect("a valid task")
}
