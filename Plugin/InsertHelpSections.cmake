# cmake -Dpages_dir=<ParaView's generated help pages> -Dsections_dir=<Plugin/Help> -P this
#
# For every <sections_dir>/<group>.<name>.html, inserts its content into the generated page of
# the same name, right after the proxy description, which ParaView's XSL writes as
# <div class="description">...</div>. A page or a description that is missing is an error:
# silently shipping help without its sections is what this script exists to prevent.
file(GLOB sections "${sections_dir}/*.html")
if(NOT sections)
  message(FATAL_ERROR "No help sections in ${sections_dir}")
endif()
set(marker "<div class=\"description\">")
foreach(section IN LISTS sections)
  get_filename_component(page_name "${section}" NAME)
  set(page "${pages_dir}/${page_name}")
  if(NOT EXISTS "${page}")
    message(FATAL_ERROR "ParaView wrote no help page ${page_name} (proxy renamed?)")
  endif()
  file(READ "${page}" html)
  if(html MATCHES "<!-- hcs help sections -->")
    continue() # already inserted (the page was not regenerated since)
  endif()
  string(FIND "${html}" "${marker}" start)
  if(start EQUAL -1)
    message(FATAL_ERROR "${page_name} has no description <div>")
  endif()
  string(SUBSTRING "${html}" ${start} -1 tail)
  string(FIND "${tail}" "</div>" end)
  math(EXPR split "${start} + ${end} + 6")
  string(SUBSTRING "${html}" 0 ${split} head)
  string(SUBSTRING "${html}" ${split} -1 rest)
  file(READ "${section}" content)
  file(WRITE "${page}" "${head}\n<!-- hcs help sections -->\n${content}${rest}")
endforeach()
