# weave::recipe: the typed recipe model (machines, materials, pieces) and the built-in surface catalogue, the
# front end's output and the compile pipeline's input; no parser here.
set(WEAVE_RECIPE_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/recipe.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/surfaces.cpp
)
# Exported so that tests/lang can build a sanitized copy of the front end.
set(WEAVE_RECIPE_SOURCES ${WEAVE_RECIPE_SOURCES} CACHE INTERNAL "sources of weave::recipe")

add_library(weave_recipe ${WEAVE_RECIPE_SOURCES})
add_library(weave::recipe ALIAS weave_recipe)
weave_public_headers(weave_recipe ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(weave_recipe PUBLIC weave::diag PRIVATE fmt::fmt)
weave_warnings(weave_recipe)
