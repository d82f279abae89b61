# The core grid of the chapter 6 gain search (sourced by search_ch6.sh and tune_ch6.sh):
# 1296 gain sets over the compensator (K_cv, K_cp, P6) and the link side (K1, lambda, P1, K3).
grid=(--grid 'controller.flexibility.Kcp=6000,9000,12000'
      --grid 'controller.flexibility.Kcv=180,220,260,300'
      --grid 'controller.flexibility.P6=200,300,500'
      --grid 'controller.feedback.K1=[300,120],[400,160]'
      --grid 'controller.lambda=15,18,20'
      --grid 'controller.adaptation.P=1,2,3'
      --grid 'controller.adaptive_feedback=[{K3: 50, Pf: 20, P4: 0.5}],[{K3: 150, Pf: 20, P4: 0.5}]')
