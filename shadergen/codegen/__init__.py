"""Stage programs from the checked surface: passes, mesh types, interfaces, layouts, backends."""
