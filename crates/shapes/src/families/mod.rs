//! The object families: one generator per family, drawing its parameters from a seed within
//! real-world sizes (millimetres) and returning a [`Blueprint`].
//!
//! Modalities (which crowd labels which family; paper sections 3 and 5):
//! - grasp (to pick up): mug, cup, teapot, pan, screwdriver, shovel, knife, hammer, bottle, watch,
//!   desk lamp, door handle, trophy;
//! - press: cell phone, game controller, laptop, alarm clock, watch, microwave;
//! - touch (statues): human, dog, rabbit.
//!
//! The watch is labelled for both grasp and press, as in the paper's figures 4 and 6.
//!
//! Frame: z up, millimetres. Containers, fixtures, clocks, microwaves and statues stand on
//! z = 0; tools and bottles stand along the z axis; the phone, controller, laptop and watch lie
//! with their top face up. Training data rotates every mesh at random, so the frame only matters
//! for `tactile shapes` output and for the latent terms, which are written in it.

mod common;
mod containers;
mod devices;
mod fixtures;
mod statues;
mod tools;

use crate::blueprint::{Blueprint, Draw};
use crate::latent::Modality;

macro_rules! families {
    ($($variant:ident $name:literal $builder:path, [$($m:ident),*], $desc:literal;)*) => {
        /// An object family.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Family { $($variant),* }

        impl Family {
            pub const ALL: &'static [Family] = &[$(Family::$variant),*];

            /// The family's name on the command line and in file names.
            pub fn name(self) -> &'static str {
                match self { $(Family::$variant => $name),* }
            }

            /// The modalities the simulated crowd labels this family for.
            pub fn modalities(self) -> &'static [Modality] {
                match self { $(Family::$variant => &[$(Modality::$m),*]),* }
            }

            /// One line on what the family is and how its members vary.
            pub fn description(self) -> &'static str {
                match self { $(Family::$variant => $desc),* }
            }

            fn build(self, d: &mut Draw) -> Blueprint {
                match self { $(Family::$variant => $builder(d)),* }
            }
        }
    };
}

families! {
    Mug "mug" containers::mug, [Grasp],
        "mug: straight, tapered or barrel body, C, D or ear-shaped handle";
    Cup "cup" containers::cup, [Grasp],
        "tea or coffee cup with a small handle and foot, or a handleless tumbler";
    Teapot "teapot" containers::teapot, [Grasp],
        "teapot: round or tall body, lid with knob, spout, back or top handle";
    Pan "pan" containers::pan, [Grasp],
        "cooking pan or skillet: shallow wall, long straight or bent handle, sometimes a helper handle";
    Screwdriver "screwdriver" tools::screwdriver, [Grasp],
        "screwdriver: fluted or round grip, long or stubby shaft, flat or cross tip";
    Shovel "shovel" tools::shovel, [Grasp],
        "shovel or spade: long shaft, D-grip or T-grip or plain end, pointed or square blade";
    Knife "knife" tools::knife, [Grasp],
        "kitchen knife: chef, bread or paring proportions, handle with or without bolster";
    Hammer "hammer" tools::hammer, [Grasp],
        "hammer: claw, ball-peen or mallet head on a straight handle";
    Bottle "bottle" containers::bottle, [Grasp],
        "bottle: water, wine or soda proportions, shoulder and neck, screw cap";
    Phone "phone" devices::phone, [Press],
        "cell phone: touch screen, side power and volume buttons, sometimes a home button";
    Controller "controller" devices::controller, [Press],
        "game controller: grips, four face buttons, d-pad, thumbsticks, shoulder buttons";
    Laptop "laptop" devices::laptop, [Press],
        "laptop: keyboard of keys, touchpad, lid open at an angle";
    AlarmClock "alarm_clock" devices::alarm_clock, [Press],
        "alarm clock: round twin-bell or box body, face, top snooze and side buttons";
    Watch "watch" devices::watch, [Grasp, Press],
        "wrist watch: round or square case, crown and side buttons, strap in a loop or laid flat";
    Microwave "microwave" devices::microwave, [Press],
        "microwave oven: cabinet, door with handle or release button, button panel";
    DeskLamp "desk_lamp" fixtures::desk_lamp, [Grasp],
        "desk lamp: base, one or two arm segments, conical or dome shade";
    DoorHandle "door_handle" fixtures::door_handle, [Grasp],
        "door handle: lever on a round or long rose, straight or curved";
    Trophy "trophy" containers::trophy, [Grasp],
        "trophy cup: bowl on a stem and stepped base, two side handles";
    Human "human" statues::human, [Touch],
        "statue of a standing person on a pedestal, arms in varied poses";
    Dog "dog" statues::dog, [Touch],
        "statue of a standing or sitting dog on a base";
    Rabbit "rabbit" statues::rabbit, [Touch],
        "statue of a sitting rabbit with long ears on a base";
}

impl Family {
    pub fn from_name(name: &str) -> Option<Family> {
        let n = name.trim().to_ascii_lowercase().replace('-', "_");
        Family::ALL.iter().copied().find(|f| f.name() == n)
    }

    /// Families the crowd labels for `modality`.
    pub fn for_modality(modality: Modality) -> Vec<Family> {
        Family::ALL
            .iter()
            .copied()
            .filter(|f| f.modalities().contains(&modality))
            .collect()
    }
}

/// The blueprint of one member of `family`, its parameters drawn from `draw`.
pub fn blueprint(family: Family, draw: &mut Draw) -> Blueprint {
    family.build(draw)
}
