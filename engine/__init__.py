"""villa engine: configuration, kinematics, vision, strategy and simulation. No printing, no CLI."""
