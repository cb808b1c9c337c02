# Bundles the console page: src/main.js and its npm packages into OUT/console.js (esbuild), and
# copies the page's own static files (*.html, *.css, assets/) beside it. The one definition of
# the bundle: the build runs it, and so does `npm run build` / `npm run dev` (WATCH=ON: esbuild
# rebuilds on every change of the sources until stopped).
# cmake -DSOURCE=bridge/web/console -DOUT=build/share/devre/console [-DWATCH=ON] -P bundle.cmake
set(ESBUILD ${SOURCE}/node_modules/.bin/esbuild)
if(NOT EXISTS ${ESBUILD})
  message(WARNING "the console page is not bundled: its npm packages are missing (deploy/setup.sh deps, or npm ci in ${SOURCE})")
  return()
endif()
file(MAKE_DIRECTORY ${OUT})
file(GLOB statics ${SOURCE}/*.html ${SOURCE}/*.css)
file(COPY ${statics} DESTINATION ${OUT})
if(IS_DIRECTORY ${SOURCE}/assets)
  file(COPY ${SOURCE}/assets DESTINATION ${OUT})
endif()
set(watch)
if(WATCH)
  set(watch --watch=forever)
endif()
execute_process(
  COMMAND ${ESBUILD} src/main.js --bundle --format=esm --target=es2020 --sourcemap --log-level=warning
          --outfile=${OUT}/console.js ${watch}
  WORKING_DIRECTORY ${SOURCE}
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "bundling the console page failed (esbuild exit ${rc})")
endif()
