"""The balance loop on board: sensor-based estimation, the plan the stabilizer tracks, and the loop
the player runs each control period (docs/balance.md)."""
