//! Dexterity measures of a finger: η = 1/κ(J) and Yoshikawa manipulability.
