# Work–precision plot of phase_bench_stiff's data file (bench/stiff_rows.hpp): achieved error
# against wall time, log-log, one panel per problem (columns) and Jacobian column (rows: the
# analytic Jacobian given to both codes, none given to either), CVODE BDF as the peer.
#   gnuplot -e "data='out/bench/stiff.dat'; png='docs/stiff_work_precision.png'" bench/stiff_work_precision.gp
if (!exists("data")) data = 'out/bench/stiff.dat'
if (!exists("png")) png = 'docs/stiff_work_precision.png'
set terminal pngcairo size 1800,900 noenhanced font ",10"
set output png
set logscale xy
set format x "1e%T"
set format y "1e%T"
set grid
set key top right font ",9"
solvers = "cvode rodas4 rodas5p radau5 bdf auto auto_rodas5p rosenbrock23"
titles = "Robertson HIRES Oregonator Van_der_Pol_(eps=1e-6)"
set multiplot layout 2,4 title "achieved error (max relative) against wall time; CVODE BDF dense as the peer"
do for [column = 0:1] {
  do for [p = 0:3] {
    set title word(titles, p + 1) . (column == 0 ? ", analytic J given to both" : ", no J given to either")
    set xlabel "wall [ms]"
    set ylabel (p == 0 ? "worst relative error at t_end" : "")
    plot for [s in solvers] data index (2 * p + column) \
         using ($12 == 1 && strcol(3) eq s ? 1e3 * $10 : 1/0):11 \
         with linespoints lw (s eq "cvode" ? 3 : 1.5) pt 7 ps 0.7 title s
  }
}
unset multiplot
