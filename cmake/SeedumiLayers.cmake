# Layers the build enforces (docs/ARCHITECTURE.md draws them).
#
# Each library belongs to one layer. Its only include directory is
# <build>/layers/<layer>/, a tree of symlinks to that layer's own source folder,
# so a target sees a folder only when it links a library of that layer: an
# upward #include does not compile, and an upward link is refused at configure
# time by seedumi_check_layer_links(). tests/layering/check_includes.py reads
# every #include against the same table in docs/ARCHITECTURE.md, so a mistake
# in either one is caught by the other.

# layer -> the source folder it owns.
set(SEEDUMI_LAYER_FOLDER_core core)
set(SEEDUMI_LAYER_FOLDER_drivers drivers)
set(SEEDUMI_LAYER_FOLDER_widgets widgets)
set(SEEDUMI_LAYER_FOLDER_pipelines app/pipelines)
set(SEEDUMI_LAYER_FOLDER_cli app/cli)
set(SEEDUMI_LAYER_FOLDER_studio app/studio)
set(SEEDUMI_LAYER_FOLDER_tests tests)
set(SEEDUMI_LAYER_FOLDER_bench bench)
set(SEEDUMI_LAYER_FOLDER_tools tools)

# layer -> the layers whose libraries it may link (itself included).
set(SEEDUMI_LAYER_LINKS_core core)
set(SEEDUMI_LAYER_LINKS_drivers core drivers)
set(SEEDUMI_LAYER_LINKS_widgets core widgets)
set(SEEDUMI_LAYER_LINKS_pipelines core drivers pipelines)
set(SEEDUMI_LAYER_LINKS_cli core drivers pipelines cli)
set(SEEDUMI_LAYER_LINKS_studio core drivers widgets pipelines studio)
set(SEEDUMI_LAYER_LINKS_tests core drivers widgets pipelines cli studio tests)
set(SEEDUMI_LAYER_LINKS_bench core drivers widgets pipelines studio bench)
set(SEEDUMI_LAYER_LINKS_tools core tools)

# The include root of one layer: <build>/layers/<layer>/<folder> -> <source>/<folder>.
function(seedumi_layer_root layer out_var)
  set(folder ${SEEDUMI_LAYER_FOLDER_${layer}})
  if(NOT folder)
    message(FATAL_ERROR "seedumi_layer: unknown layer '${layer}'")
  endif()
  set(root ${PROJECT_BINARY_DIR}/layers/${layer})
  set(link ${root}/${folder})
  if(NOT EXISTS ${link})
    get_filename_component(parent ${link} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${link} SYMBOLIC)
  endif()
  set(${out_var} ${root} PARENT_SCOPE)
endfunction()

# Puts a library or executable in a layer: its own folder on the include path
# (PUBLIC, so what links it sees it too) and the layer recorded for the link check.
function(seedumi_layer target layer)
  seedumi_layer_root(${layer} root)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "EXECUTABLE")
    target_include_directories(${target} PRIVATE ${root})
  else()
    target_include_directories(${target} PUBLIC ${root})
  endif()
  set_target_properties(${target} PROPERTIES SEEDUMI_LAYER ${layer})
  set_property(GLOBAL APPEND PROPERTY SEEDUMI_LAYERED_TARGETS ${target})
endfunction()

# Called once every target exists: each layered target may link only libraries
# of the layers SEEDUMI_LAYER_LINKS_<layer> allows. Names the offending pair.
function(seedumi_check_layer_links)
  get_property(targets GLOBAL PROPERTY SEEDUMI_LAYERED_TARGETS)
  foreach(target ${targets})
    get_target_property(layer ${target} SEEDUMI_LAYER)
    get_target_property(links ${target} LINK_LIBRARIES)
    if(NOT links)
      continue()
    endif()
    foreach(dep ${links})
      if(NOT TARGET ${dep})
        continue()
      endif()
      get_target_property(dep_layer ${dep} SEEDUMI_LAYER)
      if(NOT dep_layer)
        continue()  # third-party (Qt, torch, GTest, ...)
      endif()
      list(FIND SEEDUMI_LAYER_LINKS_${layer} ${dep_layer} allowed)
      if(allowed EQUAL -1)
        message(FATAL_ERROR "layering: ${target} (layer ${layer}) links ${dep} (layer "
                            "${dep_layer}); ${layer} may link only: ${SEEDUMI_LAYER_LINKS_${layer}}"
                            " (docs/ARCHITECTURE.md)")
      endif()
    endforeach()
  endforeach()
endfunction()
