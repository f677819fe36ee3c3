//! The world map (thesis §4.2): world features in a triangulated mesh of construction lines.
