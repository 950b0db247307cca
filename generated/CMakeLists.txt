# Committed generated dynamics (one folder per robot).
