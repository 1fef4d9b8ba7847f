"""Case studies, flights, envelope studies and the information bound."""
