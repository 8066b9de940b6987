"""What a comparison gives the user: the metrics files, the report's inputs, the clip and the farm job."""
