# eva_path: A*, guide paths, routes.
eva_add_layer(path
  SOURCES astar.cc guide_path.cc route.cc route_guide.cc
  LAYERS common map)
