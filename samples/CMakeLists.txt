# Procedural sample scenes (issue 4).
