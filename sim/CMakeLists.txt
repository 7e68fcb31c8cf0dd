# gran::sim and gran-sim: the event-driven engine (issue 3).
