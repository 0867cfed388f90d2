# Localisation comes with the process that fuses GNSS and odometry.
