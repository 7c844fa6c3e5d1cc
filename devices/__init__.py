"""Device interfaces, their messages, and (later) the zenoh transport and real drivers."""
