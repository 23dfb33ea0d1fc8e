# Paths after trainer/render was split into gl/ (the OSMesa renderer, the scene at t, the view's GL drawing)
# and charts/ (line and image plots, flight and overlay figures, heat maps, colour maps), and the plots left
# avoidance/: `sed -i -f scripts/render_paths.sed FILE...`.
s|avoidance/perception_plot\.hpp|trainer/render/charts/line_plot.hpp|g
s|trainer/render/flight_plot\.hpp|trainer/render/charts/flight_plot.hpp|g
s|trainer/render/overlay_plot\.hpp|trainer/render/charts/overlay_plot.hpp|g
s|trainer/render/heatmap\.hpp|trainer/render/charts/heatmap.hpp|g
s|trainer/render/render\.hpp|trainer/render/gl/render.hpp|g
s|trainer/render/scene\.hpp|trainer/render/gl/scene.hpp|g
s/pav::avoidance::\(PlotSeries\|PlotGuide\|PlotMark\|PlotPanel\|ColourBar\|renderLinePlot\|linePlotHeight\|renderImagePlot\)\b/pav::trainer::\1/g
s/avoidance::\(PlotSeries\|PlotGuide\|PlotMark\|PlotPanel\|ColourBar\|renderLinePlot\|linePlotHeight\|renderImagePlot\)\b/trainer::\1/g
